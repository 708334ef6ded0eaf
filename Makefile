# Single entry point. `make demo` runs the main job, `make test` builds and passes the tests.
# Both install missing Debian packages first (scripts/install-deps.sh).
BUILD ?= build
JOBS  ?= 2
OUT   ?= $(BUILD)/runs/pressed_sand
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release -DMSDM_WERROR=ON

.PHONY: deps configure build test test-all demo bench format clean

deps:
	@scripts/install-deps.sh

$(BUILD)/CMakeCache.txt:
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)

configure: deps $(BUILD)/CMakeCache.txt

build: configure
	cmake --build $(BUILD) -j$(JOBS)

test: build
	ctest --test-dir $(BUILD) -LE slow --output-on-failure -j$(JOBS)

test-all: build
	ctest --test-dir $(BUILD) --output-on-failure -j$(JOBS)

demo: build
	$(BUILD)/msdm/msdm run cases/pressed_sand.toml --out $(OUT)

bench: build
	bench/run_engine_bench.sh $(BUILD)

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf $(BUILD)
