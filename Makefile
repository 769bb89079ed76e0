# SPDX-License-Identifier: Apache-2.0
# polyvol front door.  `make demo` and `make test` are the README's two commands.
BUILD      ?= build
BUILD_TYPE ?= Release
JOBS       ?= $(shell nproc)
PYTHON     ?= /usr/bin/python3
FUZZ_SECONDS ?= 45

.PHONY: all deps configure build install-build demo test check docs bench sanitize fuzz clean

# Plain `make`: configure and build with what is installed (installs nothing; `make deps` does).
all: build

deps:
	bash scripts/install-deps.sh

configure:
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) -DPython_EXECUTABLE=$(PYTHON)

build: configure
	cmake --build $(BUILD) -j $(JOBS)

# The build after installing what is missing: what demo, test and docs start from.
install-build: deps
	@$(MAKE) --no-print-directory build

# The main job: the media presets table; Crytek Sponza (scenes/sponza/, CC BY 3.0: LICENSE.txt
# there) with the sun through the open roof making shafts between the first-floor arches, into
# build/demo/sponza/; then the procedural dusty-room (a spotlight in fog) into build/demo/render/
# (noscatter, inscatter, final .png/.exr, report.json each) — the Vulkan polygonal light volumes,
# lavapipe when there is no GPU; then the CPU preview.
# Both use the default medium table (media/lut_defaults.h: 384 x 168, Catmull-Rom), which bakes in
# tens of milliseconds; against the CPU reference Sponza's in-scatter is within 1e-4 relative RMSE
# (docs/render.md, glTF 2.0 scenes).
SPONZA_VIEW = --scene scenes/sponza/sponza.glb --sun 0,-1,0.57 --camera -10,5,3.3,6,4.4,2.4,70 \
              --medium scenes/sponza/dust.json
demo: install-build
	$(BUILD)/bin/polyvol-media
	mkdir -p $(BUILD)/demo
	$(BUILD)/bin/polyvol-render $(SPONZA_VIEW) --size 640x360 --out $(BUILD)/demo/sponza
	@echo "polyvol-render: Sponza in $(BUILD)/demo/sponza (final.png, inscatter.png, noscatter.png, *.exr)"
	$(BUILD)/bin/polyvol-render --scene dusty-room --light spot --medium fog --size 640x360 --out $(BUILD)/demo/render
	@echo "polyvol-render: images in $(BUILD)/demo/render (noscatter.png, inscatter.png, final.png, *.exr)"
	@cat $(BUILD)/demo/render/report.json
	$(BUILD)/bin/polyvol-preview --medium fog --out $(BUILD)/demo/preview.png

# Every test: the plain tree's suite (C++, Python, GPU on lavapipe), then the whole C++ suite again
# in a second tree under AddressSanitizer + UndefinedBehaviorSanitizer (LeakSanitizer on; it
# reuses the plain tree's default-size test tables), then every libFuzzer target for
# FUZZ_SECONDS each (docs/reliability.md has the budget).
test: install-build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)
	JOBS=$(JOBS) POLYVOL_TEST_TABLES_FROM=$(BUILD)/test_tables bash scripts/test-sanitizers.sh build-asan
	JOBS=$(JOBS) bash scripts/fuzz.sh build-fuzz $(FUZZ_SECONDS)

# The inner loop: the fast tests of an already built tree (every test not labelled `slow`;
# tests/CMakeLists.txt says which are and why), in under 3 minutes on two cores.  Builds nothing:
# run `make build` (or build the targets you changed) first.
check:
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -LE slow

bench: install-build
	bash scripts/run-benchmarks.sh $(BUILD)

# The API reference: Doxygen HTML from the public headers' comments into $(BUILD)/docs/html
# (index.html); undocumented public API is listed as warnings in $(BUILD)/docs/warnings.log.
docs: deps
	@$(MAKE) --no-print-directory configure
	mkdir -p $(BUILD)/docs
	POLYVOL_DOCS_OUT=$(BUILD)/docs POLYVOL_BUILD=$(BUILD) \
	  POLYVOL_VERSION=$$(sed -n 's/.*POLYVOL_VERSION_STRING "\(.*\)"/\1/p' $(BUILD)/include/media/version.h) \
	  doxygen docs/Doxyfile
	@echo "make docs: $(BUILD)/docs/html/index.html; $$(grep -c 'warning:' $(BUILD)/docs/warnings.log) warnings in $(BUILD)/docs/warnings.log:"
	@cat $(BUILD)/docs/warnings.log

# The sanitizer and fuzzing steps of `make test` on their own.
sanitize: deps
	JOBS=$(JOBS) bash scripts/test-sanitizers.sh build-asan

# Every libFuzzer target (clang) for FUZZ_SECONDS each, two at a time.
fuzz: deps
	JOBS=$(JOBS) bash scripts/fuzz.sh build-fuzz $(FUZZ_SECONDS)

clean:
	rm -rf $(BUILD)
