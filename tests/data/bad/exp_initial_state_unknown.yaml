model: good_model.yaml
data:
  - {name: a, file: good.csv, initial_state: {alpha: 0, qq: 0}}
channels: {alpha: alpha, q: q, de: de}
