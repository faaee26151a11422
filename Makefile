# synil: every target first installs what is missing (Debian packages), then builds the catkin
# workspace in build/ws (outside the source tree, git-ignored) with Debian's /usr/bin/python3.
SHELL := /bin/bash
export PATH := /usr/bin:$(PATH)

WS := $(CURDIR)/build/ws
DEVEL := $(WS)/devel
BIN := $(DEVEL)/lib/synil
RUN := source $(DEVEL)/setup.bash &&

.PHONY: all deps build test test-unit demo bench soak fuzz deb clean help

all: build

help:
	@echo "make demo   - set up, build and run the whole pipeline (BC / SynIL / IQL-sparse table)"
	@echo "              on the built-in arm task; ARGS=\"--profile paper\" for the paper's settings,"
	@echo "              ARGS=\"--profile d4rl-quick\" for the D4RL tables (locomotion robots)"
	@echo "make test   - build and run every gtest and rostest; last line 'N passed, N failed'"
	@echo "make test-unit - the fast tier: plain gtests (no ROS master), not the pipeline end to end"
	@echo "make build  - install missing Debian packages and build the catkin workspace"
	@echo "make bench  - benchmarks (machine DGEMM floor; synergy scorer vs NumPy; the Python binding"
	@echo "              vs the C++ scorer and its overhead per call; synil_score on"
	@echo "              300 bags; scoring-node latency, remote and nodelet; reward service;"
	@echo "              sim speed and 300-demo generation; IQL step and SAC update vs PyTorch and the 2-core floor;"
	@echo "              two IQL trainings side by side against one alone;"
	@echo "              DemInf's mutual_information on the 300 arm demos vs PyTorch, phase by phase)"
	@echo "make soak   - the live graph (bridge 100 Hz, recorder, scoring x2, reward service) for"
	@echo "              MINUTES=N (default 30): RSS, fds, latency, drops every 10 s; CSV, PNG,"
	@echo "              verdict in results/soak/ (ARGS=\"--help\" for the options)"
	@echo "make fuzz   - libFuzzer + ASan/UBSan on every reader; SECONDS=N each (default 60),"
	@echo "              TARGETS=\"csv bag hdf5 profile topics\" to choose"
	@echo "make deb    - a Debian package of synil (prefix /opt/synil) in build/deb/, then lintian"
	@echo "make clean  - remove build/"

deps:
	@scripts/install_deps.sh

build: deps
	@scripts/build_workspace.sh

test: deps
	@scripts/run_tests.sh

test-unit: deps
	@scripts/run_tests.sh unit

demo: build
	@scripts/demo.sh $(ARGS)

bench: build
	@$(RUN) /usr/bin/python3 scripts/bench_synergy.py --bench-bin $(BIN)/synil_bench_synergy \
	  $$([[ -x $(BIN)/synil_bench_blas_floor ]] && echo --floor-bin $(BIN)/synil_bench_blas_floor)
	@echo
	@$(RUN) /usr/bin/python3 scripts/bench_python_binding.py --bench-bin $(BIN)/synil_bench_synergy
	@echo
	@$(RUN) scripts/bench_score_bags.sh $(BIN)
	@echo
	@$(RUN) scripts/bench_ros.sh $(BIN)
	@echo
	@$(BIN)/synil_bench_sim
	@echo
	@$(RUN) /usr/bin/python3 scripts/bench_iql.py --synil-bin $(BIN)/synil_bench_iql
	@echo
	@$(RUN) /usr/bin/python3 scripts/bench_sac.py --synil-bin $(BIN)/synil_bench_sac
	@echo
	@$(RUN) /usr/bin/python3 scripts/bench_side_by_side.py --bench $(BIN)/synil_bench_iql \
	  --reps 3 -- --steps 300 --warmup 30 --no-parallel
	@echo
	@if [[ -d results/quick/demos ]]; then $(RUN) /usr/bin/python3 scripts/bench_deminf.py \
	  --synil-bin $(BIN)/synil_bench_deminf --input results/quick/demos; \
	else echo "bench_deminf: skipped (no results/quick/demos; make demo records the 300 arm demos)"; fi

MINUTES ?= 30
soak: build
	@$(RUN) /usr/bin/python3 scripts/soak/soak.py --minutes $(MINUTES) --bin $(BIN) $(ARGS)

SECONDS ?= 60
TARGETS ?= csv bag hdf5 profile topics
fuzz: deps
	@scripts/fuzz.sh $(SECONDS) "$(TARGETS)"

deb: deps
	@scripts/make_deb.sh

clean:
	rm -rf build
