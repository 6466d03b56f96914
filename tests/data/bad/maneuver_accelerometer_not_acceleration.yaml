model: good_model.yaml
duration: 5
channels: {alpha: {column: alpha_deg, unit: deg, at: [1.2, 0, 0.3], axis: x}}
