# The two main commands: `make demo` and `make test`. Both install what is missing, then build.
# Also: bench, experiments, fuzz, clean.
BUILD ?= build
JOBS  ?= $(shell nproc)
# ccache (installed with the other packages) makes rebuilds after a change cheap; CCACHE_DISABLE=1
# measures a cold build.
CMAKE_FLAGS = $(if $(shell command -v ccache),-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)

.PHONY: all deps build data demo test bench clean experiments
all: build

deps:
	@.ci/install-deps

build: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) > /dev/null
	@cmake --build $(BUILD) -j $(JOBS)

# Meshes of Debian's libcgal-demo, unpacked into the build tree (nothing fetched is committed).
data: deps
	@.ci/unpack-data $(BUILD)

demo: build data
	@examples3d/demo.sh $(BUILD)

# Every test on the Release build (with OpenCL on PoCL, the installed-package test and the Python
# test), then a fast subset again under AddressSanitizer and UndefinedBehaviorSanitizer (the
# stages where memory errors would hide, the fuzzers' findings and the command line) in a build
# without OpenCL, which also shows that the library builds and refuses --backend opencl clearly
# without it. Line tables only (-g1): sanitizer reports keep file and line, and the build takes
# half the time of -g; -Og builds a quarter faster than -O1 and runs the subset a quarter slower.
# Test files run JOBS at a time (each is its own process with its own scratch folder).
SAN      = build-sanitize
SAN_SET  = materials|regressions|partition/partition_domain|partition/cell_boundaries|interpolate/mean_value_coordinates|interpolate/cell_tables_3|interpolate/hermite_mvc|interpolate/hermite_across|interpolate/evaluate_opencl|extract/marching_squares|extract/conforming_extraction|extract/marching_cubes|io/mesh_io|io/sections_io|io/sections_rtstruct|sections/validate_sections|sections/surface_normals|sections/repair_contours|sections/contour_crossings|sections/thin_contours|io/shape_wkt|cli|xsr|core/planar
test: build data
	@cd $(BUILD) && ctest -j $(JOBS) --output-on-failure
	@cmake -S . -B $(SAN) $(CMAKE_FLAGS) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DXSR_SANITIZE=ON -DXSR_WITH_OPENCL=OFF \
	  -DXSR_BUILD_PYTHON=OFF -DXSR_BUILD_EXAMPLES=OFF -DXSR_TESTS_ONLY='^($(SAN_SET))$$' -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-Og -g1" > /dev/null
	@cmake --build $(SAN) -j $(JOBS) --target xsr_tests xsr_cli
	@mkdir -p $(SAN)/data && rm -rf $(SAN)/data/meshes && ln -s $(CURDIR)/$(BUILD)/data/meshes $(SAN)/data/meshes
	@cd $(SAN) && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ctest -j $(JOBS) --output-on-failure -R '^($(SAN_SET))$$'

bench: build data
	@cmake --build $(BUILD) -j $(JOBS) --target xsr_bench
	@$(BUILD)/bin/xsr_bench --data=$(BUILD)/data

clean:
	rm -rf $(BUILD)

# The thesis's experiments: 2D figures and table into docs/2d, the 3D table into docs/3d
# (the 3D meshes stay in build/experiments). RES3 sets the 3D grid resolution.
RES3 ?= 96
experiments: build data
	@cmake --build $(BUILD) -j $(JOBS) --target experiments_programs
	@mkdir -p docs/2d docs/3d $(BUILD)/experiments
	$(BUILD)/bin/thesis_2d $(BUILD)/data/meshes docs/2d --resolution 256
	$(BUILD)/bin/thesis_3d $(BUILD)/data/meshes $(BUILD)/experiments $(RES3)
	cp $(BUILD)/experiments/results_3d.md docs/3d/results_3d.md
	$(BUILD)/bin/gradients_3d $(BUILD)/data/meshes $(BUILD)/experiments $(RES3)
	cp $(BUILD)/experiments/gradients_3d.md docs/3d/gradients_3d.md
	$(BUILD)/bin/normals_3d $(BUILD)/data/meshes $(BUILD)/experiments $(RES3)
	cp $(BUILD)/experiments/normals_3d.md docs/3d/normals_3d.md
	python3 tools/render_mesh.py $(BUILD)/data/meshes/bunny00.off $(BUILD)/experiments/bunny00_parallel10_normals_distance.off \
	  $(BUILD)/experiments/bunny00_parallel10_normals_estimated.off $(BUILD)/experiments/bunny00_parallel10_normals.off \
	  docs/3d/normals_bunny_parallel10.png --view z --size 360
	python3 tools/render_mesh.py $(BUILD)/data/meshes/hand.off $(BUILD)/experiments/hand_parallel20_distance.off \
	  $(BUILD)/experiments/hand_parallel20_surface.off $(BUILD)/experiments/hand_parallel20_surface_across.off \
	  docs/3d/gradients_hand_parallel20.png --view x --size 360
	python3 tools/render_mesh.py $(BUILD)/data/meshes/femur.off $(BUILD)/experiments/femur_parallel10_distance.off \
	  $(BUILD)/experiments/femur_parallel10_surface.off $(BUILD)/experiments/femur_parallel10_surface_across.off \
	  docs/3d/gradients_femur_parallel10.png --view y --size 360
	$(BUILD)/bin/materials_3d $(BUILD)/data/meshes $(BUILD)/experiments $(RES3)
	cp $(BUILD)/experiments/materials_3d.md docs/3d/materials_3d.md
	$(BUILD)/bin/materials_2d docs/2d 256
	$(BUILD)/bin/xsr slice $(BUILD)/data/meshes/sphere.off --random 4 --seed 3 -o $(BUILD)/experiments/sphere4.json
	$(BUILD)/bin/xsr reconstruct $(BUILD)/experiments/sphere4.json -o $(BUILD)/experiments/sphere4_grid.off --resolution 10 --extraction grid --quiet
	$(BUILD)/bin/xsr reconstruct $(BUILD)/experiments/sphere4.json -o $(BUILD)/experiments/sphere4_conforming.off --resolution 10 --quiet
	python3 tools/render_mesh.py $(BUILD)/experiments/sphere4_grid.off $(BUILD)/experiments/sphere4_conforming.off \
	  docs/3d/extraction_conforming.png --view iso --size 360 --contours $(BUILD)/experiments/sphere4.json

# libFuzzer harnesses (tests/fuzz/): built with clang into build-fuzz/, FUZZ_SECONDS each (150).
.PHONY: fuzz
fuzz:
	@.ci/install-deps clang libclang-rt-14-dev
	@tests/fuzz/run.sh
