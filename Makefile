# The two commands of the README, and what they stand on. CMake does the building; this file
# only names the steps. JOBS defaults to 2, the size of the machines this runs on.
JOBS ?= 2
# CMake's own makefiles run under this one; their directory chatter is noise here.
MAKEFLAGS += --no-print-directory
BUILD ?= build
ASAN_BUILD ?= build-asan
MINIMAL_BUILD ?= build-minimal
FUZZ_BUILD ?= build-fuzz
VITRUM = $(BUILD)/apps/vitrum/vitrum

.PHONY: all demo test bench setup build test-release test-sanitizers test-minimal fuzz clean

all: build

setup:
	@scripts/setup.sh

build: setup
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DVITRUM_WERROR=ON >/dev/null
	@cmake --build $(BUILD) -j $(JOBS)

# Renders the built-in default scene to out/demo.png and says what it did.
demo: build
	@$(VITRUM) render --out out/demo.png

# Builds everything and runs every test: a Release build with warnings as errors, then the
# tests again under AddressSanitizer and UndefinedBehaviorSanitizer, then the program built
# without the tracer (Embree) and the window (GLFW), then a minute of fuzzing each loader target.
test: test-release test-sanitizers test-minimal fuzz

test-release: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

test-sanitizers: setup
	@cmake -S . -B $(ASAN_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVITRUM_SANITIZE=ON \
		-DVITRUM_WERROR=ON >/dev/null
	@cmake --build $(ASAN_BUILD) -j $(JOBS)
	@cd $(ASAN_BUILD) && ctest --output-on-failure -j $(JOBS)

# The build options: the program without the tracer and the window renders, and says in one
# line that it cannot trace.
test-minimal: setup
	@cmake -S . -B $(MINIMAL_BUILD) -DCMAKE_BUILD_TYPE=Release -DVITRUM_WERROR=ON \
		-DVITRUM_WITH_TRACER=OFF -DVITRUM_WITH_WINDOW=OFF -DVITRUM_BUILD_TESTS=OFF >/dev/null
	@cmake --build $(MINIMAL_BUILD) -j $(JOBS) --target vitrum
	@scripts/check_minimal_build.sh $(MINIMAL_BUILD)/apps/vitrum/vitrum

# The libFuzzer targets (fuzz/), built with clang and the sanitizers, each run over its kept
# regressions and then fuzzed for FUZZ_SECONDS (default 60).
fuzz: setup
	@cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang-14 \
		-DCMAKE_CXX_COMPILER=clang++-14 -DVITRUM_FUZZ=ON -DVITRUM_BUILD_TESTS=OFF \
		-DVITRUM_WITH_TRACER=OFF -DVITRUM_WITH_WINDOW=OFF -DVITRUM_WERROR=ON >/dev/null
	@cmake --build $(FUZZ_BUILD) -j $(JOBS) --target fuzz_targets
	@scripts/fuzz.sh $(FUZZ_BUILD)

# Regenerates BENCHMARKS.md, its charts (docs/bench) and bench/results: about 10 minutes.
bench: build
	@bench/run.sh $(BUILD)

clean:
	rm -rf $(BUILD) $(ASAN_BUILD) $(MINIMAL_BUILD) $(FUZZ_BUILD) out
