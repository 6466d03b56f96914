model: good_model.yaml
data: [no_such_log.csv]
channels: {alpha: alpha, q: q, de: de}
