# The two set-up commands of the README:
#   make demo   install what is missing, build, run `twoview pose` then `twoview depth` on the shipped pair
#   make test   install what is missing, build, run every test (ctest)
#   make test-sanitize   the whole test suite built with AddressSanitizer + UBSan (clang,
#                        build-sanitize/)
#   make test-slurm      build, then run a 2000-job rendered study through docs/studies/slurm_array.sh on
#                        a private single-node Slurm (installs slurm-wlm and munge; root) and check its
#                        shards, merge, resume and report against a local run (tests/slurm/; .ci/run runs it)
#   make fuzz            build the libFuzzer harnesses in the same folder and run each for
#                        FUZZ_SECONDS (default 60); findings go to build-sanitize/artifacts/
#   make install  build, then install into PREFIX (default /usr/local): libraries, headers,
#                 the twoview program, CMake package (find_package(twoview)), twoview.pc
#   make format          clang-format every C++ file in place (.clang-format); make format-check
#                        fails on a file that it would change (.ci/run runs it)
# Other targets: deps, build, bench, clean, train-confidence (docs/learned.md). TORCH=0 skips the optional libtorch packages.

BUILD_DIR ?= build
JOBS ?= 2
PREFIX ?= /usr/local
TORCH ?= 1
CMAKE_ARGS ?=

PACKAGES := cmake ninja-build g++ pkg-config ccache libeigen3-dev libopengv-dev libceres-dev \
  libopencv-dev libopencv-contrib-dev colmap sqlite3 libsqlite3-dev libgtest-dev libgmock-dev \
  libbenchmark-dev nlohmann-json3-dev libcli11-dev libyaml-cpp-dev python3-matplotlib \
  libhdf5-dev liblz4-dev libwebp-dev libhwy-dev python3-h5py python3-lz4 python3-numpy python3-opencv \
  python3-pytest python3-scipy pybind11-dev python3-pybind11 mypy
ifeq ($(TORCH),1)
PACKAGES += libtorch-dev python3-torch python3-torchvision
endif

# Relative paths in ccache's hash, so that a second clone reuses the first one's objects.
export CCACHE_BASEDIR := $(CURDIR)

SAMPLE := data/sample/tum_fr3
TWOVIEW := $(BUILD_DIR)/bin/twoview

SANITIZE_DIR ?= build-sanitize
SANITIZE_PACKAGES := clang libclang-rt-14-dev
FUZZ_SECONDS ?= 60
CCACHE_LAUNCHER := $$(command -v ccache >/dev/null && echo -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)

.PHONY: all deps configure build demo test test-slurm bench clean sanitize-deps test-sanitize fuzz train-confidence install \
  format format-check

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

# docs/experiments.md, "Slurm arrays". KEEP=1 keeps the temporary folder; PAIRS, WIDTH, HEIGHT,
# SHARDS, COLD_PAIRS, TIMEOUT as tests/slurm/run_slurm_test.sh says.
test-slurm: build
	TWOVIEW=$(TWOVIEW) bash tests/slurm/run_slurm_test.sh

# One instrumented build serves both (clang, build-sanitize/): AddressSanitizer + UBSan with
# libFuzzer's coverage hooks. Torch off: libtorch is not instrumented and its headers cost
# 20 s a file.
$(SANITIZE_DIR)/build.ninja:
	CXX=clang++ cmake -S . -B $(SANITIZE_DIR) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DTWOVIEW_SANITIZE=ON -DTWOVIEW_FUZZ=ON -DTWOVIEW_WITH_TORCH=OFF -DTWOVIEW_BUILD_BENCH=OFF \
	  $(CCACHE_LAUNCHER) $(CMAKE_ARGS)

sanitize-deps:
	@bash scripts/install_deps.sh $(PACKAGES) $(SANITIZE_PACKAGES)

test-sanitize: sanitize-deps $(SANITIZE_DIR)/build.ninja
	cmake --build $(SANITIZE_DIR) -j $(JOBS)
	cd $(SANITIZE_DIR) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/sanitize/lsan.supp:print_suppressions=0 \
	  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ctest --output-on-failure -j $(JOBS) --timeout 1800

fuzz: sanitize-deps $(SANITIZE_DIR)/build.ninja
	cmake --build $(SANITIZE_DIR) -j $(JOBS) --target fuzz_all
	@bash tests/fuzz/run_fuzzers.sh $(SANITIZE_DIR) $(FUZZ_SECONDS)

bench: build
	@for b in $(BUILD_DIR)/bin/bench_*; do echo "== $$b"; $$b; done

# Renders the training pairs, trains the learned match confidence on 2 cores and exports it
# with its log and the C++/Python agreement fixture (docs/learned.md).
train-confidence:
	/usr/bin/python3 learned/confidence/train.py --work $(BUILD_DIR)/confidence \
	  --output data/models/confidence_dis.pt --log data/models/confidence_dis.log

# Every tracked C++ file, formatted by clang-format (Debian's clang-format 14).
FORMAT_FILES = $$(git ls-files '*.cc' '*.h')

format:
	@bash scripts/install_deps.sh clang-format
	clang-format -i $(FORMAT_FILES)

format-check:
	@bash scripts/install_deps.sh clang-format
	clang-format --dry-run --Werror $(FORMAT_FILES)

install: build
	cmake --install $(BUILD_DIR) --prefix $(PREFIX)

clean:
	rm -rf $(BUILD_DIR)
