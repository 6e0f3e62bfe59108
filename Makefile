# intent: the two commands are `make demo` and `make test`.
# Both install missing Debian packages first (scripts/install-deps.sh), then
# configure and build the Release preset with Ninja (+ ccache when present).

PRESET  ?= release
BUILD   := build/$(PRESET)
INTENT  := $(BUILD)/cli/intent
JOBS    ?= $(shell nproc)

.PHONY: all deps build test demo bench clean

all: build

deps:
	@scripts/install-deps.sh

build: deps
	@cmake --preset $(PRESET) >/dev/null
	@cmake --build --preset $(PRESET) -j $(JOBS)

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

demo: build
	@scripts/demo.sh $(INTENT) out

bench: build
	$(INTENT) bench solver --sizes 32,512

clean:
	rm -rf build out
