model: good_model.yaml
data: [good.csv]
channels: {alpha: alpha, q: q, de: de}
fit: {outputs: [alpha, q], resample_hz: 1e7}
