model: good_model.yaml
data:
  - {name: a, file: good.csv}
  - {name: b, file: good.csv}
channels: {alpha: alpha, q: q, de: de}
