model: good_model.yaml
duration: 1e12
sample_rate: 50
channels: {alpha: {column: alpha_deg, unit: deg}}
