model: good_model.yaml
data: [good.csv]
channels:
  alpha: {column: alpha, shift: 1e308}
  q: q
  de: de
