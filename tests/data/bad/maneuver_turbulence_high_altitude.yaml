model: good_model.yaml
duration: 5
sample_rate: 50
channels: {alpha: {column: alpha_deg, unit: deg}}
turbulence: {intensity: moderate, altitude: 3000, airspeed: 100, inputs: {w: wg}}
