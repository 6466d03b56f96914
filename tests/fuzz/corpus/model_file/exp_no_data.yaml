model: good_model.yaml
