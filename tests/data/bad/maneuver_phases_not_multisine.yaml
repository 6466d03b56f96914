model: good_model.yaml
duration: 5
sample_rate: 50
channels: {alpha: {column: alpha_deg, unit: deg}}
inputs:
  de: {signal: 3211, time_unit: 0.5, amplitude: 1, unit: deg, phases: minimized}
