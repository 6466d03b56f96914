model: good_model.yaml
data: [{file: good.csv, window: [5, 1]}]
channels: {alpha: alpha, q: q, de: de}
