# Thin wrapper over CMake. `make demo` and `make test` are the README's two commands: each
# installs missing Debian packages, configures a Release build, builds in parallel and runs.
BUILD ?= build
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?=

.PHONY: all deps configure build demo test bench fuzz soak clean

all: build

configure:
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

build: configure
	cmake --build $(BUILD) -j $(JOBS)

demo:
	scripts/install-deps.sh demo
	$(MAKE) build
	scripts/run-demo.sh $(BUILD)

test:
	scripts/install-deps.sh test
	$(MAKE) build
	scripts/run-tests.sh $(BUILD)

bench:
	scripts/install-deps.sh bench
	$(MAKE) build
	scripts/run-bench.sh $(BUILD)

# Fuzzing (issue 7): builds the libFuzzer targets with clang in build-fuzz and runs each for
# FUZZ_SECONDS seconds (default 60), one after the other; see fuzz/run-fuzz.sh.
FUZZ_SECONDS ?= 60
fuzz:
	scripts/install-deps.sh fuzz
	BUILD=build-fuzz FUZZ_SECONDS=$(FUZZ_SECONDS) fuzz/run-fuzz.sh

# Soak (issue 7): one simulated hour at 30 Hz of real clips with faults through one Controller
# (puppetry-soak --minutes $(SOAK_MINUTES)); see docs/reliability.md.
SOAK_MINUTES ?= 60
soak: configure
	cmake --build $(BUILD) --target puppetry-soak -j $(JOBS)
	$(BUILD)/tests/reliability/puppetry-soak --minutes $(SOAK_MINUTES)

clean:
	rm -rf $(BUILD)
