# make demo : parse an instruction, plan, execute in MuJoCo, write pictures to demo-out/
# make test : run the test suite
# Both create .venv and install the package into it when needed.

PYTHON ?= python3.11
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

export MUJOCO_GL ?= egl
export HF_HUB_OFFLINE := 1
export TRANSFORMERS_OFFLINE := 1

DEMO_SCENE := examples/scenes/demo-unstack-relocate.json
DEMO_INSTRUCTION := put the red blocks in a line and put the green bowl to the left of the white plate
DEMO_OUT := demo-out

.PHONY: demo test install clean chromium

$(STAMP): pyproject.toml
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV) || python3 -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet torch==2.13.0
	$(BIN)/python -m pip install --quiet -e '.[dev]'
	@touch $(STAMP)

install: $(STAMP)

demo: $(STAMP)
	@mkdir -p $(DEMO_OUT)
	$(BIN)/lgmcts parse --scene $(DEMO_SCENE) "$(DEMO_INSTRUCTION)"
	$(BIN)/lgmcts plan --scene $(DEMO_SCENE) "$(DEMO_INSTRUCTION)" --out $(DEMO_OUT) --force \
	    --execute --mode gripper --video $(DEMO_OUT)/execution.mp4
	$(BIN)/lgmcts show-prior $(DEMO_SCENE) --goal $(DEMO_OUT)/goal.json --index 0 --placed 1 --force \
	    --out $(DEMO_OUT)/prior.png
	@echo "pictures and video in $(DEMO_OUT)/: start.png end.png storyboard.png prior.png prior-sequence.png sim/ execution.mp4"

# The viewer's browser test drives Debian's chromium; it skips (saying why) where none can be had.
chromium:
	@test -x /usr/bin/chromium || { test "$$(id -u)" = 0 && (apt-get update -qq && apt-get install -y -qq chromium) \
	    >/dev/null 2>&1; } || echo "chromium not installed: the viewer's browser test will skip"

test: $(STAMP) chromium
	$(BIN)/python -m pytest

clean:
	rm -rf $(VENV) demo-out
