# Thin wrapper: the two commands a new user runs. Everything real lives in CMake.
#   make demo   install missing Debian packages, configure, build, run the main job
#   make test   the same set-up, then the whole test suite (ctest), in the Release build and
#               again under AddressSanitizer + UndefinedBehaviorSanitizer (make sanitize)
#   make fuzz   each libFuzzer target for FUZZ_SECONDS (clang), JOBS at a time, seeded from
#               tests/fuzz/corpus;
#               .ci/run runs it after make test
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
GENERATOR := $(shell command -v ninja >/dev/null 2>&1 && echo Ninja || echo "Unix Makefiles")

.PHONY: all deps test-deps configure build demo test sanitize fuzz clean

all: build

deps:
	@bash cmake/install_dependencies.sh

# A configured folder is configured again (a few seconds): packages installed since, such as
# test-deps' pybind11 for the Python package, are then found.
configure: deps
	@if [ ! -f $(BUILD_DIR)/CMakeCache.txt ]; then \
	  cmake -S . -B $(BUILD_DIR) -G "$(GENERATOR)" -DCMAKE_BUILD_TYPE=Release; \
	else cmake -S . -B $(BUILD_DIR) > /dev/null; \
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

# The suite twice: the Release build, then the same tests built with AddressSanitizer,
# LeakSanitizer and UndefinedBehaviorSanitizer (build type Sanitize, CMakeLists.txt), where any
# finding fails the test.
# test-deps first, so that the build finds pybind11 (the Python package and its tests).
test: test-deps
	@$(MAKE) --no-print-directory build
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS) --timeout 300
	@$(MAKE) --no-print-directory sanitize

SANITIZE_DIR ?= build-asan
# Tests labelled `long` (about 107 s each under the sanitizers, tests/identify/CMakeLists.txt) are
# left out of the Sanitize half to keep `make test` within CI's budget; run them with
#   make sanitize SANITIZE_CTEST_ARGS=
SANITIZE_CTEST_ARGS ?= -LE long
sanitize: deps test-deps
	@if [ ! -f $(SANITIZE_DIR)/CMakeCache.txt ]; then \
	  cmake -S . -B $(SANITIZE_DIR) -G "$(GENERATOR)" -DCMAKE_BUILD_TYPE=Sanitize \
	    -DFLIGHTID_BUILD_BENCHMARKS=OFF > /dev/null; \
	fi
	@cmake --build $(SANITIZE_DIR) -j $(JOBS)
	@cd $(SANITIZE_DIR) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 \
	  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  ctest --output-on-failure -j $(JOBS) --timeout 600 $(SANITIZE_CTEST_ARGS)

FUZZ_SECONDS ?= 60
fuzz:
	@bash cmake/install_dependencies.sh fuzz
	@if [ ! -f build-fuzz/CMakeCache.txt ]; then \
	  cmake -S . -B build-fuzz -G "$(GENERATOR)" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
	    -DFLIGHTID_BUILD_TESTS=OFF -DFLIGHTID_BUILD_BENCHMARKS=OFF -DFLIGHTID_BUILD_FUZZERS=ON \
	    -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined" \
	    -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" > /dev/null; \
	fi
	@cmake --build build-fuzz -j $(JOBS) --target flight_log_fuzzer expression_fuzzer model_file_fuzzer ulog_fuzzer
	@bash cmake/run_fuzzers.sh $(FUZZ_SECONDS) $(JOBS) flight_log expression model_file ulog

clean:
	rm -rf $(BUILD_DIR) $(SANITIZE_DIR) build-fuzz
