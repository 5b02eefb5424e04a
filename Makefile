# pickplace: `make run` sets up, builds and runs the main job; `make test` runs every test.
BUILD       ?= build
ASAN_BUILD  ?= build-asan
BENCH_BUILD ?= build-bench
FUZZ_BUILD  ?= build-fuzz
# Seconds each fuzz target runs: `make fuzz`, and in `make test` (CI) and `make test-deep`.
FUZZ_SECONDS ?= 60
JOBS        ?= $(shell nproc)
CMAKE_FLAGS ?=

PREFIX      ?= /usr/local

.PHONY: all setup build test test-unit test-asan test-deep fuzz bench run docs format format-check web clean install

all: build

setup:
	@bash scripts/setup.sh

web: setup
	@bash scripts/build_web.sh

$(BUILD)/build.ninja:
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo $(CMAKE_FLAGS)

build: setup web $(BUILD)/build.ninja
	cmake --build $(BUILD) -j $(JOBS)

test: build format-check
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)
	$(MAKE) test-asan
	$(MAKE) fuzz FUZZ_SECONDS=5

# ASan + UBSan at -O1 with assertions on (a Debug build with its -O0 raised): at -O0, with no
# inlining, the sanitised tests took ten times as long (2032 s against 199 s).
test-asan: setup
	cmake -S . -B $(ASAN_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-g -O1" \
	  -DPICKPLACE_SANITIZE=ON -DPICKPLACE_BUILD_APPS=OFF
	cmake --build $(ASAN_BUILD) -j $(JOBS) --target unit_tests
	cd $(ASAN_BUILD) && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  ctest --output-on-failure -j $(JOBS) -L unit

test-deep: build
	cd $(BUILD) && PICKPLACE_DEEP=1 ctest --output-on-failure -L unit
	PICKPLACE_FUZZ_PLAN=1 $(MAKE) fuzz FUZZ_SECONDS=300

# libFuzzer targets (fuzz/, clang + ASan + UBSan, in $(FUZZ_BUILD)), each for FUZZ_SECONDS.
fuzz: setup
	FUZZ_BUILD=$(FUZZ_BUILD) JOBS=$(JOBS) bash scripts/fuzz.sh $(FUZZ_SECONDS)

# The browser test RUNS times in a row (20 by default) with both cores busy (stress-ng --cpu 2).
.PHONY: test-browser-stress
test-browser-stress: build
	bash scripts/stress_browser.sh $(or $(RUNS),20) $(BUILD)

bench: setup
	cmake -S . -B $(BENCH_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release -DPICKPLACE_BUILD_BENCH=ON
	cmake --build $(BENCH_BUILD) -j $(JOBS)
	$(BENCH_BUILD)/bin/pickplace_bench --benchmark_min_time=0.2

# The studio with the default program: prints its URL (http://127.0.0.1:8080/); Ctrl-C stops.
run: build
	$(BUILD)/bin/pickplace plan
	@echo
	$(BUILD)/bin/pickplace serve --port $(or $(PORT),8080)

docs: build
	bash scripts/make_docs.sh

# The page's JavaScript by Prettier (web/.prettierrc.json), beside clang-format for C++. Prettier
# comes from npm with the committed lockfile: `npm ci` when web/node_modules lacks it.
PRETTIER_BIN := web/node_modules/.bin/prettier
PRETTIER := $(PRETTIER_BIN) --ignore-path web/.prettierignore
JS_FILES := git ls-files 'web/src/*.js' 'web/test/*.mjs' 'web/build.mjs'
.PHONY: format-js format-check-js

$(PRETTIER_BIN):
	cd web && npm ci --no-audit --no-fund --loglevel=error

format-js: $(PRETTIER_BIN)
	$(JS_FILES) | xargs $(PRETTIER) --log-level warn --write

format-check-js: $(PRETTIER_BIN)
	@$(JS_FILES) | xargs $(PRETTIER) --list-different >/dev/null || { \
	  echo "prettier: files need formatting (run 'make format'):"; \
	  $(JS_FILES) | xargs $(PRETTIER) --list-different; exit 1; }

format: format-js
	git ls-files '*.cpp' '*.hpp' | xargs clang-format -i

format-check: format-check-js
	@bad=$$(git ls-files '*.cpp' '*.hpp' | xargs clang-format --dry-run 2>&1 | grep -c clang-format-violations || true); \
	if [ "$$bad" != "0" ]; then echo "clang-format: files need formatting (run 'make format'):"; \
	  git ls-files '*.cpp' '*.hpp' | xargs clang-format --dry-run 2>&1 | grep clang-format-violations | cut -d: -f1 | sort -u; exit 1; fi

# The library, its headers and its CMake package (find_package(pickplace)), and the command.
install: build
	cmake --install $(BUILD) --prefix $(PREFIX)

clean:
	rm -rf $(BUILD) $(ASAN_BUILD) $(BENCH_BUILD) $(FUZZ_BUILD)
