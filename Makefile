# trailscope — the two commands of the quick start:
#   make demo   installs what is missing, builds, and runs the paper's pipeline on the bundled sample
#   make test   installs what is missing, builds, and runs every test
# Other targets: build, lint, bench, sanitize, clean, deps-slurm (the Slurm test's packages).
# Variables: BUILD (build folder), JOBS (parallel jobs).
BUILD ?= build
JOBS ?= 2
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release

# ROS 1 (README, "ROS"): bag input and output, the live node trailscope_ros; rosmaster and roslaunch
# for its test and launch file. Empty it (make test ROS_DEBS=) to build without ROS.
ROS_DEBS ?= librosbag-dev libroscpp-dev libsensor-msgs-dev libgeometry-msgs-dev libnav-msgs-dev \
            libdiagnostic-msgs-dev libtf2-msgs-dev python3-rosmaster python3-roslaunch
# Debian 12 packages the build needs (checked with dpkg, installed with apt-get when root).
DEBS := cmake make g++ pkg-config libeigen3-dev libopencv-dev libpcl-dev libopengv-dev libceres-dev \
        libyaml-cpp-dev libgtest-dev libgmock-dev libbenchmark-dev libdeflate-dev clang-format \
        clang-tidy clang libclang-rt-14-dev $(ROS_DEBS)

# Debian packages of the local Slurm cluster test (tests/tools/eval/local_slurm_cluster.h), installed
# by `make deps-slurm` (.ci/run does): not in DEBS, since on a machine with systemd installing them
# enables and starts munge and the Slurm daemons. Without them that test skips with a message.
SLURM_DEBS := slurmctld slurmd slurm-client munge

DEMO_DIR ?= out/demo
DEMO_SAMPLE ?= $(BUILD)/sample/trailsim_distractors
DEMO_CONFIG ?= configs/paper.yaml

.PHONY: deps deps-slurm configure build test demo lint bench sanitize clean

# $(call install_debs,PACKAGES): installs the missing ones (as root), or says how.
define install_debs
	@missing=""; for p in $(1); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = "0" ]; then \
	    echo "installing:$$missing"; \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $$missing; \
	  else \
	    echo "missing Debian packages; run:"; echo "  sudo apt-get update && sudo apt-get install -y$$missing"; exit 1; \
	  fi; \
	fi
endef

deps:
	$(call install_debs,$(DEBS))

deps-slurm:
	$(call install_debs,$(SLURM_DEBS))

configure: deps
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)

build: configure
	cmake --build $(BUILD) -j$(JOBS)

test: build
	cd $(BUILD) && ctest --output-on-failure -j$(JOBS)

# The demo needs only the command lines and the plugins, not the tests and benchmarks.
demo: configure
	cmake --build $(BUILD) -j$(JOBS) --target trailscope trailscope-sim
	@scripts/demo.sh "$(BUILD)" "$(DEMO_CONFIG)" "$(DEMO_SAMPLE)" "$(DEMO_DIR)"

bench: build
	@for b in $(BUILD)/benchmarks/*_benchmark; do [ -x "$$b" ] && taskset -c 0 "$$b"; done; true

# clang-format over every C++ file, then clang-tidy (.clang-tidy: the house dialect) over every
# translation unit of the build; any finding fails the target.
lint: configure
	@files=$$(git ls-files '*.cpp' '*.h'); \
	clang-format --dry-run --Werror $$files || { echo "lint: clang-format findings above"; exit 1; }
	@run-clang-tidy -p $(BUILD) -quiet -j$(JOBS) "$$(pwd)/(framework|plugins|tools|libs|ros|tests|benchmarks|examples)/" \
	  || { echo "lint: clang-tidy findings above"; exit 1; }

# ASan+UBSan and TSan trees (clang; libclang-rt-14-dev holds the sanitizer and libFuzzer runtimes)
# with their unit tests, and each libFuzzer harness for FUZZ_SECONDS (scripts/sanitize.sh).
sanitize: deps
	JOBS=$(JOBS) scripts/sanitize.sh

clean:
	rm -rf $(BUILD)
