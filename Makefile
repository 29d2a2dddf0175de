# Cognitive factory: set-up, build, demo, tests and benchmarks.
# `make demo` and `make test` each run `setup` and `build` first.

SHELL      := /bin/bash
ROOT       := $(abspath .)
VENV       := $(ROOT)/.venv
PYTHON     := $(VENV)/bin/python
WS         := $(ROOT)/catkin_ws
JOBS       ?= 2
export PATH := $(VENV)/bin:$(PATH)
SUDO       := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
APT_LIST   := $(ROOT)/apt-packages.txt
OUT        ?= $(ROOT)/out
SCENARIO   ?= $(ROOT)/config/scenarios/toy_factory.yaml
LIGHT      ?= 0           # make demo LIGHT=1: ground-truth poses, no Kinects, no obstacle

CMAKE_ARGS := -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=$(PYTHON) \
              -DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache \
              -DCATKIN_ENABLE_TESTING=ON

FUZZ_COUNT ?= 1000000

.PHONY: all setup apt venv build demo test bench fuzz soak lint format clean

all: build

setup: apt venv

# Install only the Debian packages that are missing, so a second run takes seconds.
apt:
	@missing=$$(grep -v '^\s*#' $(APT_LIST) | grep -v '^\s*$$' | while read -r pkg; do \
	    dpkg-query -W -f='$${Status}\n' "$$pkg" 2>/dev/null | grep -q '^install ok installed' || echo "$$pkg"; \
	  done); \
	if [ -n "$$missing" ]; then \
	  echo "setup: installing Debian packages:" $$missing; \
	  $(SUDO) apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -q --no-install-recommends $$missing; \
	else echo "setup: Debian packages present"; fi

# The venv sees Debian's ROS Python (system site packages) and adds the pinned PyPI packages.
venv: $(VENV)/.requirements.stamp

$(VENV)/.requirements.stamp: requirements.txt
	@[ -x $(PYTHON) ] || /usr/bin/python3 -m venv --system-site-packages $(VENV)
	$(PYTHON) -m pip install -q --disable-pip-version-check -r requirements.txt
	@touch $@

build: setup
	@[ -e $(WS)/src/CMakeLists.txt ] || ln -s /usr/share/catkin/cmake/toplevel.cmake $(WS)/src/CMakeLists.txt
	cd $(WS) && catkin_make -j$(JOBS) $(CMAKE_ARGS) 2>&1 | tail -n 40; exit $${PIPESTATUS[0]}

demo: build
	@mkdir -p $(OUT)
	source $(WS)/devel/setup.bash && DEMO_LIGHT=$(LIGHT) launch/scripts/demo $(SCENARIO) $(OUT)

test: build
	source $(WS)/devel/setup.bash && tests/scripts/run_all_tests

bench: build
	@mkdir -p $(OUT)
	source $(WS)/devel/setup.bash && rosrun factory_planning cogfactory bench all --json $(OUT)/bench.json

# Every fuzz harness (src/factory_planning/test/fuzzers.py) with FUZZ_COUNT inputs each (10^6 by
# default; `make test` runs 10^4): a table of tried / accepted / refused / crashed / wrong / hung.
fuzz: build
	@mkdir -p $(OUT)
	source $(WS)/devel/setup.bash && $(PYTHON) src/factory_planning/test/fuzz_main.py \
	  --count $(FUZZ_COUNT) --json $(OUT)/fuzz.json

# Generated factories run live on mocks with Kinects and cameras, one at a time
# (tests/scripts/soak): 20 seeds, the last three with 4-5 teams; a table (seed, teams, robots,
# time, replans, faults, verdict) in $(SOAK_OUT)/soak.md and soak.json, outside the source tree.
SOAK_SEEDS ?= 0-16,100:4,101:5,102:5
SOAK_OUT   ?= /tmp/factory-soak
SOAK_TIME_LIMIT ?= 900
soak: build
	source $(WS)/devel/setup.bash && tests/scripts/soak --seeds $(SOAK_SEEDS) --out $(SOAK_OUT) \
	  --time-limit $(SOAK_TIME_LIMIT)

# catkin_lint (offline rosdep database from tests/lint/), ruff (if ruff.toml is there) and
# clang-format --dry-run; ends naming each linter that failed.
lint: setup
	tests/scripts/lint

# Applies .clang-format to the C++ tree (what `make lint` checks).
format:
	git ls-files --cached --others --exclude-standard -- '*.cpp' '*.h' '*.hpp' '*.cc' | xargs -r clang-format -i

clean:
	rm -rf $(WS)/build $(WS)/devel $(OUT)
