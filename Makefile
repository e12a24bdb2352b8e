# The two commands of the README, for a fresh Debian 12 machine as root:
#   make demo   installs what is missing, builds in Release, runs the reference study
#   make test   installs what is missing, builds, runs the whole test suite (ctest)
#   make fuzz   builds the readers' libFuzzer harnesses with clang, runs each for FUZZ_SECONDS
#               (make test runs them for 30 s each)
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
OUT ?= out/study

.PHONY: all deps configure build demo test bench fuzz format clean

all: build

deps:
	./scripts/install-deps.sh

# The product is built and tested with both optional back ends (IPOPT, CSDP): configuring fails without them.
configure: deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release -DSEMIACTIVE_WITH_IPOPT=ON -DSEMIACTIVE_WITH_CSDP=ON

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

demo: build
	./scripts/demo.sh $(BUILD_DIR) $(OUT)

test: build
	ctest --test-dir $(BUILD_DIR) --output-on-failure -j $(JOBS)

bench: build
	./scripts/run-benchmarks.sh $(BUILD_DIR)

# libFuzzer runs of the readers (clang): FUZZ_SECONDS per harness, in $(BUILD_DIR)/fuzz/runs/.
FUZZ_SECONDS ?= 60
fuzz: configure
	./scripts/fuzz.sh $(BUILD_DIR) $(FUZZ_SECONDS)

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf $(BUILD_DIR)
