model: no_such_model.yaml
data: [good.csv]
channels: {alpha: alpha, q: q, de: de}
