model: good_model.yaml
data: [good.csv]
channels: {alpha: alpha, q: q, de: de}
fit: {method: frequency_equation_error}
