# The experiment of model.yaml (tests/apps/CMakeLists.txt, apps/cli_fit_many_parameters).
model: model.yaml
time: time
data: [../bad/support/good.csv]
channels: {alpha: alpha, q: q, de: de}
fit: {outputs: [alpha, q], multiple_shooting: always, shooting_interval: 0.4, max_iterations: 5}
