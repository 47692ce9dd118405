# The two set-up commands of the README:
#   make demo   install what is missing, build, run `twoview pose` then `twoview depth` on the shipped pair
#   make test   install what is missing, build, run every test (ctest)
#   make install  build, then install into PREFIX (default /usr/local): libraries, headers,
#                 the twoview program, CMake package (find_package(twoview)), twoview.pc
# Other targets: deps, build, bench, clean. TORCH=0 skips the optional libtorch packages.

BUILD_DIR ?= build
JOBS ?= 2
PREFIX ?= /usr/local
TORCH ?= 1
CMAKE_ARGS ?=

PACKAGES := cmake ninja-build g++ pkg-config ccache libeigen3-dev libopengv-dev libceres-dev \
  libopencv-dev libopencv-contrib-dev colmap sqlite3 libsqlite3-dev libgtest-dev libgmock-dev \
  libbenchmark-dev nlohmann-json3-dev libcli11-dev libyaml-cpp-dev python3-matplotlib \
  libhdf5-dev liblz4-dev libwebp-dev libhwy-dev python3-h5py python3-lz4 python3-numpy python3-opencv
ifeq ($(TORCH),1)
PACKAGES += libtorch-dev python3-torch
endif

# Relative paths in ccache's hash, so that a second clone reuses the first one's objects.
export CCACHE_BASEDIR := $(CURDIR)

SAMPLE := data/sample/tum_fr3
TWOVIEW := $(BUILD_DIR)/bin/twoview

.PHONY: all deps configure build demo test bench clean install

all: build

deps:
	@bash scripts/install_deps.sh $(PACKAGES)

$(BUILD_DIR)/build.ninja:
	cmake -S . -B $(BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=Release \
	  $$(command -v ccache >/dev/null && echo -DCMAKE_CXX_COMPILER_LAUNCHER=ccache) $(CMAKE_ARGS)

configure: deps $(BUILD_DIR)/build.ninja

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

demo: build
	$(TWOVIEW) pose --image0 $(SAMPLE)/rgb0.png --image1 $(SAMPLE)/rgb1.png \
	  --intrinsics $$(cat $(SAMPLE)/intrinsics.txt) --gt-pose $(SAMPLE)/T_0to1.txt \
	  --output $(BUILD_DIR)/demo_pose.json
	@cat $(BUILD_DIR)/demo_pose.json; echo
	$(TWOVIEW) depth --image0 $(SAMPLE)/rgb0.png --image1 $(SAMPLE)/rgb1.png \
	  --intrinsics $$(cat $(SAMPLE)/intrinsics.txt) --pose $(BUILD_DIR)/demo_pose.json \
	  --output-dir $(BUILD_DIR)/demo_depth
	@echo "pose: $(BUILD_DIR)/demo_pose.json; depth, confidence, point cloud, COLMAP model: $(BUILD_DIR)/demo_depth/"

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS) --timeout 600

bench: build
	@for b in $(BUILD_DIR)/bin/bench_*; do echo "== $$b"; $$b; done

install: build
	cmake --install $(BUILD_DIR) --prefix $(PREFIX)

clean:
	rm -rf $(BUILD_DIR)
