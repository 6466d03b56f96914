# Thin wrapper: the two commands a new user runs. Everything real lives in CMake.
#   make demo   install missing Debian packages, configure, build, run the main job
#   make test   the same set-up, then the whole test suite (ctest)
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
GENERATOR := $(shell command -v ninja >/dev/null 2>&1 && echo Ninja || echo "Unix Makefiles")

.PHONY: all deps test-deps configure build demo test sanitize fuzz clean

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

# Developer checks, not part of `make test` yet (see tests/fuzz/CMakeLists.txt):
#   make sanitize   the input-facing tests and the bad-input corpus under ASan + UBSan
#   make fuzz       each libFuzzer target for FUZZ_SECONDS (clang), seeded from tests/fuzz/corpus
SANITIZE_TESTS := test_core_expression_test test_io_flight_log_test test_io_model_file_test \
  test_io_experiment_file_test test_models_compiled_model_test test_identify_experiment_test \
  test_identify_output_error_test
sanitize: deps
	@cmake -S . -B build-asan -G "$(GENERATOR)" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFLIGHTID_BUILD_BENCHMARKS=OFF \
	  -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined" \
	  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" > /dev/null
	@cmake --build build-asan -j $(JOBS) --target flightid_cli $(SANITIZE_TESTS)
	@cd build-asan && ctest --output-on-failure -R '^(core/expression|io/flight_log|io/model_file|io/experiment_file|models/compiled_model|identify/experiment|identify/output_error)_test$$|^apps/bad_inputs$$'

FUZZ_SECONDS ?= 60
fuzz: deps
	@cmake -S . -B build-fuzz -G "$(GENERATOR)" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
	  -DFLIGHTID_BUILD_TESTS=OFF -DFLIGHTID_BUILD_BENCHMARKS=OFF -DFLIGHTID_BUILD_FUZZERS=ON \
	  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined" \
	  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" > /dev/null
	@cmake --build build-fuzz -j $(JOBS) --target flight_log_fuzzer expression_fuzzer model_file_fuzzer
	@for f in flight_log expression model_file; do mkdir -p build-fuzz/corpus/$$f && \
	  build-fuzz/tests/fuzz/$${f}_fuzzer -max_total_time=$(FUZZ_SECONDS) -max_len=4096 -timeout=10 \
	    build-fuzz/corpus/$$f tests/fuzz/corpus/$$f 2>&1 | grep -E "DONE|ERROR|SUMMARY" || exit 1; done

clean:
	rm -rf $(BUILD_DIR) build-asan build-fuzz
