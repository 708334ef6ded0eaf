# Single entry point. `make demo` runs the main job, `make test` builds and passes the tests.
# Both install missing Debian packages first (scripts/install-deps.sh).
BUILD ?= build
JOBS  ?= 2
OUT   ?= $(BUILD)/runs/validation
# Rendering the figures needs an X display; xvfb-run provides one when there is none.
XVFB  := $(shell command -v xvfb-run >/dev/null 2>&1 && [ -z "$$DISPLAY" ] && echo "xvfb-run -a")
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release -DMSDM_WERROR=ON -DMSDM_NATIVE=ON

.PHONY: deps configure build test test-all demo figures robustness wear-final wear-final-ch3 wear-final-ch4 bench format clean

deps:
	@scripts/install-deps.sh

$(BUILD)/CMakeCache.txt:
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)

configure: deps $(BUILD)/CMakeCache.txt

build: configure
	cmake --build $(BUILD) -j$(JOBS)

test: build
	ctest --test-dir $(BUILD) -LE slow --output-on-failure -j$(JOBS) --output-junit ctest-junit.xml

test-all: build
	ctest --test-dir $(BUILD) --output-on-failure -j$(JOBS)

# The main job: the default validation suites with their gates: strain fields against the FEM
# (validation/suite.toml) and wear against the thesis's findings (validation/wear_suite.toml).
# Both run even when the first fails; the exit code is non-zero if either has a failed gate.
demo: build
	@$(XVFB) $(BUILD)/validation/msdm-validate suite --out $(OUT); s1=$$?; \
	$(BUILD)/validation/msdm-validate wear --out $(OUT)/wear; s2=$$?; \
	echo "reports: $(OUT)/summary.md (strain fields), $(OUT)/wear/summary.md (wear)"; \
	exit $$(( s1 | s2 ))

# The thesis's figures (validation/figures.toml): PNG + CSV each and figures.md in
# $(OUT)/figures; GALLERY=docs also rewrites docs/gallery.md.
figures: build
	@$(XVFB) $(BUILD)/validation/msdm-validate figures --out $(OUT)/figures $(if $(GALLERY),--gallery $(GALLERY))

# Opt-in: every chapter 2/3/5 claim re-checked at the thesis's resolution with seeds 2 and 3 and
# dt/2 (validation/wear_suite_robust.toml, about 35 minutes on 2 cores), with its gates.
robustness: build
	$(BUILD)/validation/msdm-validate wear --suite validation/wear_suite_robust.toml \
	  --gates validation/wear_gates_robust.toml --out $(OUT)/robustness

# Opt-in: issue 14's reruns on the final numerics (docs/g65.md), each resumable after Ctrl-C:
# chapter 5 (about 29 core-hours), chapters 2 and 3 (about 7.5), chapter 4 (about 80).
wear-final: build
	$(BUILD)/validation/msdm-validate wear --suite validation/wear_suite_final.toml \
	  --gates validation/wear_gates_final.toml --out $(OUT)/wear_final --jobs 2 --resume

wear-final-ch3: build
	$(BUILD)/validation/msdm-validate wear --suite validation/wear_suite_final_ch3.toml \
	  --gates validation/wear_gates_final_ch3.toml --out $(OUT)/wear_final_ch3 --jobs 2 --resume

wear-final-ch4: build
	$(BUILD)/validation/msdm-validate wear --suite validation/wear_suite_final_ch4.toml \
	  --gates validation/wear_gates_final_ch4.toml --out $(OUT)/wear_final_ch4 --jobs 2 --resume

bench: build
	bench/run_engine_bench.sh $(BUILD)
	bench/run_g65_bench.sh $(BUILD)
	bench/run_step_bench.sh $(BUILD)
	bench/run_thesis_code_bench.sh $(BUILD)
	bench/run_figures_bench.sh $(BUILD)
	bench/run_fem_bench.sh $(BUILD)

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp' '*.cc' '*.h')

clean:
	rm -rf $(BUILD)
