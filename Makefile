# asvnav: every target installs missing Debian packages and rebuilds what is stale first.
JOBS ?= $(shell nproc)
BIN := build/release/bin/asvnav
OUT ?= out

.PHONY: all deps build build-asan build-fuzz run test test-release test-asan bench fuzz format \
	format-check lint clean install deb

all: build

deps:
	@scripts/install-deps

build: deps
	@cmake --preset release >/dev/null
	@cmake --build --preset release -j $(JOBS)

build-asan: deps
	@cmake --preset asan >/dev/null
	@cmake --build --preset asan -j $(JOBS)

run: build
	@scripts/run-main $(BIN) $(OUT)

test: test-release test-asan

# The release suite includes a short seeded run of the fuzz targets (ctest fuzz_short).
test-release: build build-fuzz
	@ctest --preset release -j $(JOBS)

# The sanitizer suite is the library's unit tests (ASVNAV_SANITIZER_SUITE, CMakeLists.txt: no
# program and no CLI tests) without the statistical Monte Carlo tests (Consistency.NeesAndNis*,
# InsConsistency.*, ModelAiding.*, SmoothedEstimator.*; CMakePresets.json, and the files that
# hold only them are not compiled, tests/CMakeLists.txt): their code paths are those of the
# other tests, and under the sanitizers they and the CLI tests' Monte Carlo runs took most of
# the CI time; the release suite runs them. It is compiled without debug information (-g0,
# CMakePresets.json): a report names the functions; rebuild with -g for file and line.
test-asan: build-asan
	@ctest --preset asan -j $(JOBS)

# cmake --install of the release build into PREFIX (default /usr/local; docs/library.md).
PREFIX ?= /usr/local
install: build
	@cmake --install build/release --prefix $(PREFIX)

# The Debian package (docs/library.md): build/release/asvnav_VERSION_ARCH.deb, installable with
# apt install ./build/release/asvnav_*.deb.
deb: build
	@cd build/release && cpack -G DEB

bench: build
	@scripts/run-bench build/release/bench

build-fuzz: deps
	@cmake --preset fuzz >/dev/null
	@cmake --build --preset fuzz -j $(JOBS) --target fuzz_all

fuzz: build-fuzz
	@scripts/run-fuzz build/fuzz/fuzz $${FUZZ_SECONDS:-60}

FORMAT_FILES = find src apps bindings ros tests bench fuzz \( -name '*.cpp' -o -name '*.h' \) -print0

format: deps
	@$(FORMAT_FILES) | xargs -0 clang-format -i

# Fails, listing the places, if any file differs from what `make format` would make of it.
format-check: deps
	@$(FORMAT_FILES) | xargs -0 clang-format --dry-run -Werror

# The format check, then clang-tidy (.clang-tidy) over src/, apps/ and ros/. clang-tidy reads the
# compile commands of build/lint, a configuration without precompiled headers (clang cannot
# read GCC's); it is configured only, never built. eval/study.cpp is left out: it captures a
# structured binding in a lambda (C++20), which clang 14's front end rejects.
lint: format-check
	@cmake -S . -B build/lint -DCMAKE_BUILD_TYPE=Release -DCMAKE_DISABLE_PRECOMPILE_HEADERS=ON \
	  -DCMAKE_EXPORT_COMPILE_COMMANDS=ON >/dev/null
	@run-clang-tidy -quiet -p build/lint -j $(JOBS) '$(CURDIR)/(src|apps|ros)/(?!asvnav/eval/study\.cpp$$)'

clean:
	rm -rf build
