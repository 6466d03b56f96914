model: good_model.yaml
data: [good.csv]
channels:
  alpha: alpha
  q: {column: q, unit: m/s}
  de: de
