model: good_model.yaml
duration: 5
sample_rate: 50
channels: {alpha: {column: alpha_deg, unit: deg}}
turbulence: {sigma: 1.5, length: 533, airspeed: 100, inputs: {w: wg}}
