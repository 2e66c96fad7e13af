# Two commands: `make demo` and `make test`. Both install what is missing, then build.
BUILD ?= build
JOBS  ?= $(shell nproc)
DATA   = $(BUILD)/data/meshes/femur.off

.PHONY: all deps build data demo test bench clean
all: build

deps:
	@.ci/install-deps

build: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release > /dev/null
	@cmake --build $(BUILD) -j $(JOBS)

# Meshes of Debian's libcgal-demo, unpacked into the build tree (nothing fetched is committed).
data: deps
	@mkdir -p $(BUILD)/data
	@test -f $(DATA) || tar xzf /usr/share/doc/libcgal-dev/data.tar.gz -C $(BUILD) \
	    data/meshes/femur.off data/meshes/hand.off data/meshes/bunny00.off \
	    data/meshes/elephant.off data/meshes/knot1.off data/meshes/eight.off data/meshes/sphere.off

demo: build data
	@examples3d/demo.sh $(BUILD)

test: build data
	@cd $(BUILD) && ctest --output-on-failure

bench: build data
	@$(BUILD)/bin/xsr_bench

clean:
	rm -rf $(BUILD)
