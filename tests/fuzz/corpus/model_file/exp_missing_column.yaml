model: good_model.yaml
data: [good.csv]
channels: {alpha: alpha, q: q_dps, de: de}
