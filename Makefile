# The two commands of the README's quick start, and a few more.
#   make demo   set up, build, run the main job on the bundled data -> report/
#   make test   set up, build, run every test
# Both install missing Debian packages first (cmake/setup.sh).

BUILD     ?= build
JOBS      ?= $(shell nproc)
REPORT    ?= report
CMAKE_ARGS ?=

.PHONY: all setup configure build test demo bench sanitize clean

all: build

setup:
	@bash cmake/setup.sh

configure: setup
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_ARGS) > /dev/null

build: configure
	@cmake --build $(BUILD) -j$(JOBS)

test: build
	@cd $(BUILD) && ctest --output-on-failure -j$(JOBS)

demo: build
	@bash apps/scripts/demo.sh $(BUILD)/bin/dome $(REPORT)

# Speed figures for docs/PERFORMANCE.md.
bench: build
	@bash apps/scripts/bench.sh $(BUILD)

# The tests again under AddressSanitizer and UndefinedBehaviorSanitizer.
sanitize:
	@$(MAKE) --no-print-directory test BUILD=build-asan CMAKE_ARGS="-DDOME_SANITIZE=ON -DDOME_BUILD_BENCHMARKS=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo"

# The libFuzzer harnesses (tests/fuzz, docs/FUZZING.md), with clang in build-asan.
FUZZ_SECONDS ?= 600
.PHONY: fuzz
fuzz: setup  ## builds build-asan with clang and runs each harness for FUZZ_SECONDS (default 600)
	@CXX=clang++ cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDOME_SANITIZE=ON -DDOME_FUZZ=ON -DDOME_BUILD_BENCHMARKS=OFF > /dev/null
	@cmake --build build-asan -j$(JOBS) --target dome_fuzzers
	@bash cmake/fuzz.sh build-asan $(FUZZ_SECONDS)

clean:
	rm -rf build build-asan $(REPORT)
