// Flags that several commands take, defined once (gflags are global); each
// command that takes one names it in its FLIGHTID_REGISTER_COMMAND, so
// `flightid help <command>` lists it there and nowhere else.
#include <gflags/gflags.h>

DEFINE_string(parameters,
              "",
              "A fit's output folder (DIR of 'flightid fit --out=DIR'): its "
              "estimates are the parameter values (predict flies them; modes, "
              "linearize, trim and simulate use the identified model; "
              "frequency-response compares the data with it).");

// modes and init.
DEFINE_string(model,
              "",
              "modes: the derivative table (CSV name,value,unit[,note]) or "
              "state-space file (states,...; A,...; B,...) to analyse. init: "
              "the model file (YAML) the experiment fits.");
// simulate and init.
DEFINE_string(log,
              "",
              "simulate: the CSV log to write; the truth table is written "
              "beside it as <log>.truth.csv and the experiment that fits it "
              "as <log>.experiment.yaml. init: the CSV log(s) to fit, "
              "comma-separated.");
// The output folder and the one-line summary of `fit` and `reconstruct`.
DEFINE_string(
    out,
    "",
    "Folder for estimates.csv, fit.json and timehistories.csv (written "
    "atomically: complete or not at all; reconstruct adds log.csv, the "
    "corrected channels, and reconstruction.txt). Empty: print the summary "
    "only.");
DEFINE_bool(quiet, false, "Print only the one-line summary.");
