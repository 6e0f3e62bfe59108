# intent: the two commands are `make demo` and `make test`.
# Both install missing Debian packages first (scripts/install-deps.sh), then
# configure and build the Release preset with Ninja (+ ccache when present).

PRESET  ?= release
BUILD   := build/$(PRESET)
INTENT  := $(BUILD)/cli/intent
JOBS    ?= $(shell nproc)

FUZZ_SECONDS ?= 60

.PHONY: all deps build test test-sanitize fuzz demo bench docs format-check clean

all: build

deps:
	@scripts/install-deps.sh

build: deps
	@cmake --preset $(PRESET) >/dev/null
	@cmake --build --preset $(PRESET) -j $(JOBS)

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

# The whole suite again, built with ASan + UBSan in build/sanitize.
test-sanitize: deps
	@cmake --preset sanitize >/dev/null
	@cmake --build --preset sanitize -j $(JOBS)
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=1 \
	LSAN_OPTIONS=suppressions=$(CURDIR)/tests/sanitize/lsan.supp:print_suppressions=0 \
	UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	ctest --test-dir build/sanitize --output-on-failure -j $(JOBS) --timeout 1500

# Every reader's libFuzzer target for FUZZ_SECONDS each (clang 14).
fuzz: deps
	@scripts/fuzz.sh $(FUZZ_SECONDS)

demo: build
	@scripts/demo.sh $(INTENT) out

bench: build
	$(INTENT) bench solver --sizes 32,512

# The API references: C++ from the public headers (Doxygen, build/docs/html/index.html) and Python from
# the package's docstrings (Sphinx, build/docs/python/index.html); a warning of either fails the target.
docs: build
	@mkdir -p build/docs
	doxygen docs/Doxyfile
	INTENT_PYTHONPATH=$(CURDIR)/$(BUILD)/python /usr/bin/python3 -m sphinx -W --keep-going -q -b html docs/python build/docs/python
	@echo "build/docs/html/index.html build/docs/python/index.html"

# Every tracked C++ file as .clang-format says, the check CI runs first (clang-format 14 from install-deps).
format-check:
	git ls-files '*.cpp' '*.hpp' | xargs clang-format --dry-run --Werror

clean:
	rm -rf build out
