model: good_model.yaml
data:
  - {name: a, file: good.csv}
  - {name: a, file: good.csv, window: [0, 0.5]}
channels: {alpha: alpha, q: q, de: de}
