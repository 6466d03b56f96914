model: good_model.yaml
data: [good.csv]
channels: {alpha: alpha, q: q, de: de}
fit: {method: frequency_output_error, band: [0.5, 20]}
