# Thin wrapper: the two commands a new user runs. Everything real lives in CMake.
#   make demo   install missing Debian packages, configure, build, run the main job
#   make test   the same set-up, then the whole test suite (ctest)
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
GENERATOR := $(shell command -v ninja >/dev/null 2>&1 && echo Ninja || echo "Unix Makefiles")

.PHONY: all deps test-deps configure build demo test clean

all: build

deps:
	@bash cmake/install_dependencies.sh

configure: deps
	@if [ ! -f $(BUILD_DIR)/CMakeCache.txt ]; then \
	  cmake -S . -B $(BUILD_DIR) -G "$(GENERATOR)" -DCMAKE_BUILD_TYPE=Release; \
	fi

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

# The main job on the bundled data: the NT-33A's published modes, then fit, validate and report
# its two flight-test-like maneuvers (apps/demo_command.cc).
demo: build
	@$(BUILD_DIR)/apps/flightid modes --model=datasets/aircraft/nt33a/derivatives.csv
	@$(BUILD_DIR)/apps/flightid demo --datasets=datasets --demo_out=$(BUILD_DIR)/demo

test-deps:
	@bash cmake/install_dependencies.sh test

test: build test-deps
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS) --timeout 300

clean:
	rm -rf $(BUILD_DIR)
