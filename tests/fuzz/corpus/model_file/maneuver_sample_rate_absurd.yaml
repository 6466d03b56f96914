model: good_model.yaml
duration: 5
sample_rate: 1e9
channels: {alpha: {column: alpha_deg, unit: deg}}
