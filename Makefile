# The regrasp planner's pipeline. Every stage is incremental: a stage reruns only when its inputs
# (the manifest, the meshes, the cell files, an upstream stage's artifacts, or the code) changed,
# so a second `make all` does no work. A stage whose binary does not exist yet says so and fails.
#
#   make all         assets, grasps, placements, clusters, reach, graph, experiment (embedded default)
#   make test        the whole test suite
#   make bench       the benchmarks (release build, fixed inputs)
#   make demo        plan one task with the query CLI
#   make render      pictures of grasps, placements and graphs under data/render/
#   make clean       remove data/ artifacts (keeps the committed meshes)

CARGO    ?= cargo
DATA     ?= data
MANIFEST ?= assets/objects.toml
CELL     ?= assets/cells/default.toml
BIN      := $(or $(CARGO_TARGET_DIR),target)/release

STAGES   := grasps placements clusters reach graph experiment
CODE     := Cargo.toml Cargo.lock $(shell find pipeline query -name '*.rs' -o -name Cargo.toml 2>/dev/null)
CELLS    := $(CELL) $(wildcard assets/robots/*.toml assets/grippers/*.toml)
MESHES   := $(wildcard assets/objects/*.stl assets/objects/*.obj)
STAMP     = $(DATA)/.stamps/$(1)

.PHONY: all assets test bench demo clean build render $(STAGES)
.DELETE_ON_ERROR:

all: experiment

build:
	$(CARGO) build --release --workspace --bins

# Runs stage $(1) with the given arguments, or fails saying the stage is not built yet.
define run_stage
	@if [ ! -f pipeline/src/bin/$(1).rs ]; then \
	  echo "make: the $(1) stage is not built yet (no pipeline/src/bin/$(1).rs); nothing written" >&2; exit 1; fi
	$(CARGO) build --release -p regrasp-pipeline --bin $(1)
	$(BIN)/$(1) $(2)
	@mkdir -p $(DATA)/.stamps && touch $(call STAMP,$(1))
endef

# The committed meshes are the embedded default; `make assets` regenerates them byte for byte.
assets: $(CODE) $(MANIFEST)
	$(CARGO) build --release -p regrasp-pipeline --bin assets
	$(BIN)/assets --manifest $(MANIFEST)

grasps: $(call STAMP,grasps)
$(call STAMP,grasps): $(CODE) $(MANIFEST) $(MESHES) $(CELLS)
	$(call run_stage,grasps,--manifest $(MANIFEST) --cell $(CELL) --data $(DATA))

# Placements and reach are computed for every grasp; clusters needs the plane placements' usable
# grasps (its coverage representatives), and the graph selects each k's grasp set.
placements: $(call STAMP,placements)
$(call STAMP,placements): $(call STAMP,grasps)
	$(call run_stage,placements,--manifest $(MANIFEST) --cell $(CELL) --data $(DATA))

clusters: $(call STAMP,clusters)
$(call STAMP,clusters): $(call STAMP,placements)
	$(call run_stage,clusters,--manifest $(MANIFEST) --data $(DATA))

reach: $(call STAMP,reach)
$(call STAMP,reach): $(call STAMP,placements)
	$(call run_stage,reach,--manifest $(MANIFEST) --cell $(CELL) --data $(DATA))

graph: $(call STAMP,graph)
$(call STAMP,graph): $(call STAMP,reach) $(call STAMP,clusters)
	$(call run_stage,graph,--manifest $(MANIFEST) --cell $(CELL) --data $(DATA) --out $(DATA)/regrasp.sqlite)

# The PNG figures need a TrueType font (DejaVu, part of this machine kind's image); install it from
# Debian's packages when it is missing (the SVG figures need none).
FONT     ?= /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf

experiment: $(call STAMP,experiment)
$(call STAMP,experiment): $(call STAMP,graph)
	@test -f $(FONT) || (apt-get update -q && apt-get install -y -q fonts-dejavu-core) || \
	  echo "make: no font at $(FONT): the PNG figures will be missing (the SVGs are written)" >&2
	$(call run_stage,experiment,--cell $(CELL) --manifest $(MANIFEST) --data $(DATA) --font $(FONT) \
	  --db $(DATA)/regrasp.sqlite --out $(DATA)/results)

demo: $(call STAMP,graph)
	$(CARGO) build --release -q -p regrasp-query --bin query
	$(BIN)/query inspect --db $(DATA)/regrasp.sqlite --object el
	@# Exit code 2 means "no plan" (the JSON says why): still a successful demo.
	$(BIN)/query plan --db $(DATA)/regrasp.sqlite --cell $(CELL) --object el --supports plane,gripper \
	  --k 24 --start 2,0.5,0.0,0.0 --goal 3,0.5,0.0,1.57 --pretty || test $$? -eq 2

# Pictures under $(DATA)/render/<object>/: grasps, the k = 24 grasp set (once clustered) and
# the placements on each support (once placed). Cheap, so it always reruns.
render: $(call STAMP,grasps)
	$(CARGO) build --release -p regrasp-pipeline --bin render
	$(BIN)/render all --manifest $(MANIFEST) --cell $(CELL) --data $(DATA) --out $(DATA)/render

test:
	$(CARGO) build --release --workspace --bins
	$(CARGO) test --release --workspace

bench:
	$(CARGO) bench --workspace

clean:
	rm -rf $(DATA)/*/ $(DATA)/regrasp.sqlite $(DATA)/.stamps
