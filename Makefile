# crankdamp - top-level Makefile (`make help` lists the targets)
#
# Variables: CC (gcc), VARIANT (release | asan | clang), BUILD (build),
# V=1 (whole command lines).  CFLAGS, CPPFLAGS, LDFLAGS and LDLIBS given on
# the command line are added to the project's own flags, never replace them.

# no built-in rules: they would try to remake the included .d files
MAKEFLAGS += --no-builtin-rules
.SUFFIXES:

ifeq ($(origin CC),default)
  CC := gcc
endif
VARIANT ?= release
BUILD   ?= build

# The warnings, written once: the host build, the freestanding check and the
# Cortex-M builds (port/cortex-m/cortex-m.mk) all use them.
CD_WARN := -std=c99 -Wall -Wextra -Wpedantic -Wconversion -Wshadow \
           -Wmissing-prototypes -Wstrict-prototypes -Wold-style-definition \
           -Wcast-qual -Wundef -Werror

ifeq ($(VARIANT),coverage)
  # `make coverage`: gcov counters, no optimisation (lines map to code);
  # atomic counters, because sweep, doe and calibrate count on threads (a
  # torn update leaves a negative count that gcovr cannot read)
  CD_OPT := -O0 -g --coverage -fprofile-update=atomic
  CD_LDSAN := --coverage
else ifeq ($(VARIANT),fuzz)
  # `make fuzz`: clang, every object instrumented for libFuzzer and the
  # sanitizers; only the fuzz targets link the fuzzer's main
  CD_OPT := -O1 -g -fno-omit-frame-pointer \
            -fsanitize=fuzzer-no-link,address,undefined,float-cast-overflow -fno-sanitize-recover=all
  CD_LDSAN := -fsanitize=fuzzer,address,undefined,float-cast-overflow
else ifeq ($(VARIANT),asan)
  CD_OPT := -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined,float-cast-overflow \
            -fno-sanitize-recover=all
  CD_LDSAN := -fsanitize=address,undefined,float-cast-overflow
else
  CD_OPT := -O2 -g
  CD_LDSAN :=
endif

CD_CPPFLAGS := -D_POSIX_C_SOURCE=200809L
CD_CFLAGS   := $(CD_WARN) $(CD_OPT)
# GSL (libgsl-dev): the calibration's nonlinear least squares (tools/fit);
# its CBLAS calls resolve in the reference BLAS that LAPACK links already.
# NLopt (libnlopt-dev): the consistency check's bounded extremes and minimax
CD_LDLIBS   := -lgsl -lnlopt -llapack -lblas -lm

# ---- layers ---------------------------------------------------------------
# Each folder is a layer and is compiled with the -I folders of itself and
# the layers below it only, so that an include that goes up or sideways does
# not compile; `make layers-check` also reads every include against this
# list (tools/scripts/layers.sh).  Bottom up:
LAYERS := core port/host port/cortex-m port/cortex-m/examples port/cortex-m/template tables \
          tools/io tools/physics tools/fit tools/gen tools/cli
LAYER_core                   := core
LAYER_port/host              := port/host core
LAYER_port/cortex-m          := port/cortex-m core
LAYER_port/cortex-m/examples := port/cortex-m/examples port/cortex-m core tables
# the template firmware a user copies: the core and the user's tables only
LAYER_port/cortex-m/template := port/cortex-m/template core
LAYER_tables                 := tables core
LAYER_tools/io               := tools/io core
LAYER_tools/physics          := tools/physics tools/io core
LAYER_tools/fit              := tools/fit tools/physics tools/io core
LAYER_tools/gen              := tools/gen tools/physics tools/io core
LAYER_tools/cli              := tools/cli tools/gen tools/fit tools/physics tools/io port/host core
# tests see every layer (and the committed tables)
LAYER_tests := tests tools/cli tools/gen tools/fit tools/physics tools/io port/host tables core
# the layer of a source file: its folder, or tests for anything under tests/
layer_of = $(if $(filter tests%,$(1)),tests,$(patsubst %/,%,$(dir $(1))))
inc_of = $(addprefix -I,$(LAYER_$(call layer_of,$(1))))

OBJ := $(BUILD)/obj/$(VARIANT)

# V=1 shows the whole command lines
ifeq ($(V),1)
  Q :=
else
  Q := @
endif

# built once per number type (the host links the core three times, with
# suffixed entry points cd_step_f64, cd_step_f32, cd_step_q31)
PER_TYPE  := core/crankdamp.c port/host/host_port.c tools/gen/gen_memory_type.c
IO_SRC    := $(wildcard tools/io/*.c)
PHYS_SRC  := $(wildcard tools/physics/*.c)
FIT_SRC   := $(wildcard tools/fit/*.c)
GEN_SRC   := $(filter-out $(PER_TYPE),$(wildcard tools/gen/*.c))
CLI_SRC   := $(filter-out tools/cli/main.c,$(wildcard tools/cli/*.c))
HOST_SRC  := $(filter-out $(PER_TYPE),$(wildcard port/host/*.c))
TEST_SRC  := $(wildcard tests/test_*.c)
TSUP_SRC  := $(filter-out $(TEST_SRC),$(wildcard tests/*.c))

NUM_TYPES := f64 f32 q31
NUM_f64 := CD_NUM_DOUBLE
NUM_f32 := CD_NUM_FLOAT
NUM_q31 := CD_NUM_FIXED
NUM_OBJ := $(foreach f,$(PER_TYPE),$(foreach v,$(NUM_TYPES),$(OBJ)/$(basename $(f))_$(v).o))
LIB_OBJ  := $(patsubst %.c,$(OBJ)/%.o,$(IO_SRC) $(PHYS_SRC) $(FIT_SRC) $(GEN_SRC) $(HOST_SRC) $(CLI_SRC)) $(NUM_OBJ)
TSUP_OBJ := $(patsubst %.c,$(OBJ)/%.o,$(TSUP_SRC))
TESTS    := $(patsubst tests/%.c,$(OBJ)/bin/%,$(TEST_SRC))
# the test sources of one number type (the committed generated tables, the
# multi-rate runs), compiled once per number type for the tests
TTYPE_SRC := $(wildcard tests/per_type/*.c)
TTYPE_OBJ := $(foreach f,$(TTYPE_SRC),$(foreach v,$(NUM_TYPES),$(OBJ)/$(basename $(f))_$(v).o))
CLI      := $(OBJ)/bin/crankdamp

REF_INI := tables/ruby70.ini

.PHONY: all cli tests check check-one check-summary demo tables tables-check bench deps clean \
        freestanding-check link-check layers-check help target qemu-check target-report lib-cortex-m \
        template-check readme-check soak
.DELETE_ON_ERROR:
# objects made through pattern chains are kept (no rebuild of the tests
# every run)
.SECONDARY: $(LIB_OBJ) $(TSUP_OBJ) $(TTYPE_OBJ) $(patsubst %.c,$(OBJ)/%.o,$(TEST_SRC))
# jobs for the builds of `make check` (the tests themselves run in order)
JOBS ?= $(shell nproc 2>/dev/null || echo 2)

all: cli
	@if [ "$(VARIANT)" = release ]; then cp $(CLI) $(BUILD)/crankdamp; fi

help:
	@echo "crankdamp: make TARGET [VARIANT=release|asan|clang] [V=1] [CFLAGS=... added to the project's]"
	@echo ""
	@echo "  make                    build/crankdamp, the host CLI"
	@echo "  make demo               the main job on the built-in Ruby 7.0 reference (build/demo)"
	@echo "  make fuzz               libFuzzer on the INI, CSV and description readers, FUZZ_SECONDS (60) each"
	@echo "  make coverage           lines of core/ and tools/ run by make check's tests (gcov, gcovr)"
	@echo "  make check              every test: CMocka under gcc, ASan+UBSan and clang; tables-check;"
	@echo "                          freestanding-check; link-check; layers-check; install-check"
	@echo "                          (summary here, log in build/check)"
	@echo "  make tables             regenerate tables/ from tables/ruby70.ini"
	@echo "  make tables-check       the committed tables are byte-identical to a regeneration"
	@echo "  make freestanding-check the core needs nothing but itself (host and Cortex-M)"
	@echo "  make link-check         an application links only against a core of its number type"
	@echo "  make layers-check       no include goes up or sideways between the layers"
	@echo "  make misra-check        MISRA C:2012 over core/ (cppcheck): nothing beyond core/MISRA.md"
	@echo "  make misra-list         the MISRA findings as core/MISRA.md table rows"
	@echo "  make bench              timings and instruction counts (figures, not tests)"
	@echo "  make soak               the core over 10^8 steps of a randomised duty in each number type"
	@echo "                          (SOAK_STEPS, SOAK_SEED): flags, energy balance, oil against double,"
	@echo "                          the same final state twice; a few minutes, not in make check"
	@echo "  make target             Cortex-M images (QEMU machines mps2-an386, mps2-an385, microbit)"
	@echo "  make target ENGINE=path/to/engine.ini [NUM=float|fixed] [CPU=m4f|m3|m0]"
	@echo "                          that engine's tables, Cortex-M libraries (fixed: pinned to its Q"
	@echo "                          formats, libcrankdamp_m3_fixed_NAME.a) and template firmware"
	@echo "  make qemu-check         the images under QEMU, bit-compared with their host twins; then"
	@echo "                          template-check (the template firmware for tests/data/i4d20.ini),"
	@echo "                          health-check (the health counters' images) and readme-check"
	@echo "                          (the README's firmware examples as written)"
	@echo "  make target-report      instructions per step, sizes, stack, per image; then the health"
	@echo "                          counters' cost (instr_per_ms_health, tables --health)"
	@echo "  make target-profile     where the instructions go, per function and source line"
	@echo "  make lib-cortex-m       static libraries of the core per Cortex-M CPU"
	@echo "  make install            the CLI, its manual, the core's headers, host libraries and pkg-config"
	@echo "                          files under PREFIX (/usr/local), DESTDIR honoured; make uninstall"
	@echo "  make install-check      install into a scratch DESTDIR, build consumers with pkg-config"
	@echo "  make cmake-check        the CMake build: a Cortex-M4F image by add_subdirectory under QEMU,"
	@echo "                          bit-compared with its host twin; FetchContent and find_package consumers"
	@echo "  make deps               install (as root) or name the Debian packages"
	@echo "  make clean              remove build/"

cli: $(CLI)

# every object: the project's flags, then the user's; the -I folders of its
# layer only
$(OBJ)/%.o: %.c
	@mkdir -p $(dir $@)
	@echo "  CC    $(VARIANT) $<"
	$(Q)$(CC) $(CD_CPPFLAGS) $(call inc_of,$<) $(CPPFLAGS) $(CD_CFLAGS) $(CFLAGS) -MMD -MP -c $< -o $@

define PER_TYPE_RULE
$(OBJ)/$(basename $(1))_%.o: $(1)
	@mkdir -p $$(dir $$@)
	@echo "  CC    $$(VARIANT) $$< ($$*)"
	$$(Q)$$(CC) $$(CD_CPPFLAGS) $$(call inc_of,$$<) $$(CPPFLAGS) $$(CD_CFLAGS) $$(CFLAGS) \
	  -DCD_NUM=$$(NUM_$$*) -DCD_SUFFIX=$$* -MMD -MP -c $$< -o $$@
endef
$(foreach f,$(PER_TYPE),$(eval $(call PER_TYPE_RULE,$(f))))

$(CLI): $(OBJ)/tools/cli/main.o $(LIB_OBJ)
	@mkdir -p $(dir $@)
	@echo "  LD    $(VARIANT) $@"
	$(Q)$(CC) $(CD_LDSAN) $(LDFLAGS) -o $@ $^ $(CD_LDLIBS) $(LDLIBS)

define TTYPE_RULE
$(OBJ)/$(basename $(1))_%.o: $(1) tables/cd_ruby70.c
	@mkdir -p $$(dir $$@)
	@echo "  CC    $$(VARIANT) $$< ($$*)"
	$$(Q)$$(CC) $$(CD_CPPFLAGS) $$(call inc_of,$$<) $$(CPPFLAGS) $$(CD_CFLAGS) $$(CFLAGS) \
	  -DCD_NUM=$$(NUM_$$*) -DCD_SUFFIX=$$* -Dcd_ruby70_tables=cd_ruby70_tables_$$* -MMD -MP -c $$< -o $$@
endef
$(foreach f,$(TTYPE_SRC),$(eval $(call TTYPE_RULE,$(f))))

$(OBJ)/bin/test_%: $(OBJ)/tests/test_%.o $(TSUP_OBJ) $(TTYPE_OBJ) $(LIB_OBJ)
	@mkdir -p $(dir $@)
	@echo "  LD    $(VARIANT) $@"
	$(Q)$(CC) $(CD_LDSAN) $(LDFLAGS) -o $@ $^ -lcmocka $(CD_LDLIBS) $(LDLIBS)

tests: $(TESTS) $(CLI)

# Run every test binary of this variant, one summary line each; the whole
# output in build/check/VARIANT/NAME.log.  The tests find the CLI through
# CRANKDAMP (tests that run it as a process) and data by relative path.
CHECK_LOG := $(BUILD)/check
check-one: tests
	@mkdir -p $(CHECK_LOG)/$(VARIANT); fail=0; for t in $(TESTS); do \
	  n=$$(basename $$t); log=$(CHECK_LOG)/$(VARIANT)/$$n.log; \
	  if CRANKDAMP=$(CLI) $$t > $$log 2>&1; then r=ok; else r=FAILED; fail=1; fi; \
	  p=$$(sed -n 's/^\[  PASSED  \] \([0-9]*\) test.*/\1/p' $$log | tail -n 1); \
	  f=$$(sed -n 's/^\[  FAILED  \] \([0-9]*\) test.*/\1/p' $$log | tail -n 1); \
	  printf 'check: %-8s %-24s %4s passed %3s failed  %s\n' $(VARIANT) $$n "$${p:-0}" "$${f:-0}" $$r; \
	  if [ $$r = FAILED ]; then tail -n 40 $$log; fi; \
	done; exit $$fail

check-summary:
	@p=0; f=0; for log in $(CHECK_LOG)/*/*.log; do \
	  a=$$(sed -n 's/^\[  PASSED  \] \([0-9]*\) test.*/\1/p' $$log | tail -n 1); \
	  b=$$(sed -n 's/^\[  FAILED  \] \([0-9]*\) test.*/\1/p' $$log | tail -n 1); \
	  p=$$((p + $${a:-0})); f=$$((f + $${b:-0})); \
	done; echo "check: total $$p tests passed, $$f failed (3 builds); full logs in $(CHECK_LOG)/"

check: deps-check
	@rm -rf $(CHECK_LOG) && mkdir -p $(CHECK_LOG)
	@$(MAKE) --no-print-directory -j$(JOBS) VARIANT=release tests > $(CHECK_LOG)/build-release.txt 2>&1 || \
	  { cat $(CHECK_LOG)/build-release.txt; exit 1; }
	@$(MAKE) --no-print-directory VARIANT=release check-one
	@$(MAKE) --no-print-directory -j$(JOBS) VARIANT=asan tests > $(CHECK_LOG)/build-asan.txt 2>&1 || \
	  { cat $(CHECK_LOG)/build-asan.txt; exit 1; }
	@$(MAKE) --no-print-directory VARIANT=asan check-one
	@$(MAKE) --no-print-directory -j$(JOBS) VARIANT=asan fuzz-replay > $(CHECK_LOG)/fuzz-replay.txt 2>&1 || \
	  { cat $(CHECK_LOG)/fuzz-replay.txt; exit 1; }; grep '^fuzz-replay' $(CHECK_LOG)/fuzz-replay.txt
	@$(MAKE) --no-print-directory -j$(JOBS) VARIANT=clang CC=clang tests > $(CHECK_LOG)/build-clang.txt 2>&1 || \
	  { cat $(CHECK_LOG)/build-clang.txt; exit 1; }
	@$(MAKE) --no-print-directory VARIANT=clang CC=clang check-one
	@$(MAKE) --no-print-directory tables-check > $(CHECK_LOG)/tables-check.txt 2>&1 || \
	  { cat $(CHECK_LOG)/tables-check.txt; exit 1; }; grep '^tables-check' $(CHECK_LOG)/tables-check.txt
	@$(MAKE) --no-print-directory freestanding-check > $(CHECK_LOG)/freestanding-check.txt 2>&1 || \
	  { cat $(CHECK_LOG)/freestanding-check.txt; exit 1; }; \
	  echo "freestanding-check: $$(grep -c ' ok ' $(CHECK_LOG)/freestanding-check.txt) objects ok (host double/float/fixed, M4F float, M0 and M3 fixed)"
	@$(MAKE) --no-print-directory link-check > $(CHECK_LOG)/link-check.txt 2>&1 || \
	  { cat $(CHECK_LOG)/link-check.txt; exit 1; }; \
	  echo "link-check: $$(grep -c ', as it must' $(CHECK_LOG)/link-check.txt) matching application/library pairs link, $$(grep -c 'refused, undefined' $(CHECK_LOG)/link-check.txt) mismatched pairs do not; cd_init of an undersized cd_output: CD_ERR_DIMENSION"
	@$(MAKE) --no-print-directory layers-check
	@$(MAKE) --no-print-directory misra-check > $(CHECK_LOG)/misra-check.txt 2>&1 || \
	  { cat $(CHECK_LOG)/misra-check.txt; exit 1; }; grep '^misra' $(CHECK_LOG)/misra-check.txt
	@$(MAKE) --no-print-directory install-check > $(CHECK_LOG)/install-check.txt 2>&1 || \
	  { cat $(CHECK_LOG)/install-check.txt; exit 1; }; grep '^install-check' $(CHECK_LOG)/install-check.txt
	@$(MAKE) --no-print-directory check-summary

# ---- fuzzing (tests/fuzz) ---------------------------------------------------
# Four libFuzzer targets: the INI parser, the CSV reader, the whole
# description loader, and the loader followed by the table generator.  `make fuzz` runs each for FUZZ_SECONDS from the
# committed seed corpus (tests/fuzz/corpus/T, inputs it finds go to
# build/fuzz/T) and puts any crash, leak or hang into tests/fuzz/crashes/T,
# to be committed: `make check` replays the corpus and every crash through
# the same entry points under ASan+UBSan (fuzz-replay, no fuzzer runtime).
FUZZ_TARGETS := ini csv engine gen
FUZZ_SECONDS ?= 60
FUZZ_SUP := $(OBJ)/tests/fuzz/fuzz_text.o $(OBJ)/tests/fuzz/fuzz_scratch.o
.SECONDARY: $(patsubst %.c,$(OBJ)/%.o,$(wildcard tests/fuzz/*.c))

$(OBJ)/fuzz/replay_%: $(OBJ)/tests/fuzz/fuzz_%.o $(OBJ)/tests/fuzz/replay.o $(FUZZ_SUP) $(LIB_OBJ)
	@mkdir -p $(dir $@)
	@echo "  LD    $(VARIANT) $@"
	$(Q)$(CC) $(CD_LDSAN) $(LDFLAGS) -o $@ $^ $(CD_LDLIBS) $(LDLIBS)

$(OBJ)/fuzz/fuzz_%: $(OBJ)/tests/fuzz/fuzz_%.o $(FUZZ_SUP) $(LIB_OBJ)
	@mkdir -p $(dir $@)
	@echo "  LD    $(VARIANT) $@"
	$(Q)$(CC) $(CD_LDSAN) $(LDFLAGS) -o $@ $^ $(CD_LDLIBS) $(LDLIBS)

fuzz-replay: $(foreach t,$(FUZZ_TARGETS),$(OBJ)/fuzz/replay_$(t))
	@for t in $(FUZZ_TARGETS); do \
	  printf 'fuzz-replay: %-7s ' $$t; \
	  timeout 600 $(OBJ)/fuzz/replay_$$t tests/fuzz/corpus/$$t tests/fuzz/crashes/$$t || exit 1; \
	done

fuzz: deps-fuzz
	@$(MAKE) --no-print-directory -j$(JOBS) VARIANT=fuzz CC=clang \
	  $(foreach t,$(FUZZ_TARGETS),$(BUILD)/obj/fuzz/fuzz/fuzz_$(t))
	@for t in $(FUZZ_TARGETS); do \
	  mkdir -p $(BUILD)/fuzz/$$t tests/fuzz/crashes/$$t; \
	  echo "fuzz: $$t for $(FUZZ_SECONDS) s"; \
	  $(BUILD)/obj/fuzz/fuzz/fuzz_$$t -max_total_time=$(FUZZ_SECONDS) -timeout=10 \
	    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix=tests/fuzz/crashes/$$t/ \
	    $(BUILD)/fuzz/$$t tests/fuzz/corpus/$$t > $(BUILD)/fuzz/$$t.log 2>&1; \
	  r=$$?; grep -E '^stat::number_of_executed_units|^stat::new_units_added' $(BUILD)/fuzz/$$t.log; \
	  echo "fuzz: $$t exit $$r, findings: $$(ls tests/fuzz/crashes/$$t | wc -l) (log $(BUILD)/fuzz/$$t.log)"; \
	done

# ---- coverage ------------------------------------------------------------------
# The lines of core/ and tools/ (and each folder of tools/) that the tests of
# `make check` run, the CLI processes they start and the fuzz inputs'
# replay included: gcov counters of a VARIANT=coverage build, summed by
# gcovr.  Figures, not a test.
COV_FOLDERS := tools/io tools/physics tools/gen tools/cli tools
coverage: deps-coverage
	@mkdir -p $(BUILD)
	@find $(BUILD)/obj/coverage -name '*.gcda' -delete 2>/dev/null || true
	@$(MAKE) --no-print-directory -j$(JOBS) VARIANT=coverage tests \
	  $(foreach t,$(FUZZ_TARGETS),$(BUILD)/obj/coverage/fuzz/replay_$(t)) > $(BUILD)/coverage-build.txt 2>&1 || \
	  { cat $(BUILD)/coverage-build.txt; exit 1; }
	@$(MAKE) --no-print-directory VARIANT=coverage check-one > $(BUILD)/coverage-tests.txt 2>&1 || \
	  { tail -n 60 $(BUILD)/coverage-tests.txt; exit 1; }
	@$(MAKE) --no-print-directory VARIANT=coverage fuzz-replay >> $(BUILD)/coverage-tests.txt 2>&1
	@# (gcovr's report goes to a file of build/: given /dev/null, gcovr run as
	@# root replaces the device with a regular file)
	@# core/ is built once per number type; gcovr 5 cannot merge the three
	@# (their functions differ by #if), so each type is summed on its own
	@for t in $(NUM_TYPES); do \
	  rm -rf $(BUILD)/coverage-core-$$t && mkdir -p $(BUILD)/coverage-core-$$t && \
	  cp $(BUILD)/obj/coverage/core/crankdamp_$$t.gc* $(BUILD)/coverage-core-$$t/ && \
	  l=$$(gcovr -r . --filter core/ --print-summary -o $(BUILD)/coverage-core-$$t.txt $(BUILD)/coverage-core-$$t \
	       2>/dev/null | sed -n 's/^lines: *//p'); \
	  printf 'coverage: %-14s lines %s\n' "core ($$t)" "$$l"; \
	done
	@for d in $(COV_FOLDERS); do \
	  l=$$(gcovr -r . --object-directory $(BUILD)/obj/coverage --filter "$$d/" --print-summary \
	       -o $(BUILD)/coverage-$$(echo $$d | tr / _).txt $(BUILD)/obj/coverage 2>/dev/null | sed -n 's/^lines: *//p'); \
	  printf 'coverage: %-14s lines %s\n' $$d "$$l"; \
	done

demo: deps-demo all
	@sh tools/scripts/demo.sh $(BUILD)/crankdamp $(REF_INI) $(BUILD)/demo

# The generated tables are a pure function of the committed description.
tables: all
	$(BUILD)/crankdamp tables $(REF_INI) -o tables

tables-check: all
	@rm -rf $(BUILD)/tables-check && mkdir -p $(BUILD)/tables-check
	@$(BUILD)/crankdamp tables $(REF_INI) -o $(BUILD)/tables-check
	@for f in $(BUILD)/tables-check/*; do \
	  cmp $$f tables/$$(basename $$f) || { \
	    echo "tables-check: tables/$$(basename $$f) differs from a fresh regeneration (run 'make tables')"; \
	    exit 1; }; \
	done; echo "tables-check: regenerated tables are byte-identical"
	@# the version guard: against a core of another table format the
	@# generated source must not compile
	@if printf '#include "cd_tables.h"\n#undef CD_TABLE_VERSION\n#define CD_TABLE_VERSION 9999\n#include "cd_ruby70.c"\n' | \
	    $(CC) -x c -std=c99 -fsyntax-only -Icore -Itables - 2>/dev/null; then \
	  echo "tables-check: the version guard of tables/cd_ruby70.c does not fire"; exit 1; \
	else echo "tables-check: the version guard refuses a core of another table format"; fi

# No include goes up or sideways: every quoted include of every file of a
# layer must resolve in the layer's own list (LAYER_* above).  The check
# then proves itself: a copy of the tree with an upward include planted in
# port/host must fail it.
LAYER_ARGS = $(foreach l,$(LAYERS),"$(l): $(LAYER_$(l))")
layers-check:
	@sh tools/scripts/layers.sh . $(LAYER_ARGS)
	@rm -rf $(BUILD)/layers-selftest && mkdir -p $(BUILD)/layers-selftest
	@cp -r core port tools tables $(BUILD)/layers-selftest/
	@printf '#include "gen_tables.h"\n' >> $(BUILD)/layers-selftest/port/host/host.c
	@if sh tools/scripts/layers.sh $(BUILD)/layers-selftest $(LAYER_ARGS) > $(BUILD)/layers-selftest.txt 2>&1; then \
	  echo "layers-check: a planted upward include (port/host -> tools/gen) was not caught"; exit 1; \
	else echo "layers-check: a planted upward include is refused: $$(grep -m1 'port/host/host.c' $(BUILD)/layers-selftest.txt)"; fi

# MISRA C:2012 over the core (cppcheck's misra addon, the three number
# types): every finding must be a recorded deviation of core/MISRA.md
# (tools/scripts/misra.sh).  The check then proves itself: a copy of the
# core with an unused macro planted (rule 2.5) must fail it.
misra-check: deps-check
	@sh tools/scripts/misra.sh . $(CURDIR)/$(BUILD)/misra core/MISRA.md
	@rm -rf $(BUILD)/misra-selftest && mkdir -p $(BUILD)/misra-selftest && cp -r core $(BUILD)/misra-selftest/
	@printf '#define CD_MISRA_PLANTED 1\n' >> $(BUILD)/misra-selftest/core/crankdamp.c
	@if MISRA_TYPES=DOUBLE sh tools/scripts/misra.sh $(BUILD)/misra-selftest $(CURDIR)/$(BUILD)/misra-selftest/out \
	    $(CURDIR)/core/MISRA.md > $(BUILD)/misra-selftest.txt 2>&1; then \
	  echo "misra-check: a planted finding (rule 2.5) was not caught"; exit 1; \
	else echo "misra-check: a planted finding is refused: $$(grep -m1 'CD_MISRA_PLANTED' $(BUILD)/misra-selftest.txt)"; fi
misra-list: deps-check
	@sh tools/scripts/misra.sh . $(CURDIR)/$(BUILD)/misra core/MISRA.md --list

# The core must need nothing but itself: compile it freestanding for the
# host and for Cortex-M, check that it exports exactly the entry points of
# its number type (cd_init_f64 / cd_step_f64 / cd_outputs_f64 /
# cd_step_outputs_f64 / cd_qformat_mismatch_f64 / cd_table_crc_f64, _f32, _q31;
# crankdamp.h), and
# fail on any undefined symbol other than these
# compiler support routines (libgcc, not libc), each for a reason:
#   __aeabi_lmul     64-bit multiply (fixed build: exact products on M0)
#   __aeabi_ldivmod, __aeabi_uldivmod
#                    64-bit division (fixed build: the damper's implicit solve,
#                    the SMA fractions)
#   __aeabi_llsl, __aeabi_llsr, __aeabi_lasr
#                    64-bit shifts by a run-time count (the Q-format shifts) on M0
#   __aeabi_idiv, __aeabi_uidiv, __aeabi_idivmod, __aeabi_uidivmod
#                    32-bit division on M0 (no divide instruction)
#   __divdi3, __moddi3, __udivdi3
#                    the same 64-bit division on 32-bit hosts (none on x86-64)
#   __clzdi2, __clzsi2
#                    leading zeros on M0 (no CLZ instruction): the fixed
#                    build's constant-time reciprocal
# The fixed builds are soft-float (M0, M3): any floating-point operation
# would appear as a call to __aeabi_dadd, __aeabi_fmul, ..., which is not in
# the list, so this check also proves the fixed build free of floating point.
FS_ALLOWED := __aeabi_lmul __aeabi_ldivmod __aeabi_uldivmod __aeabi_llsl __aeabi_llsr __aeabi_lasr \
              __aeabi_idiv __aeabi_uidiv __aeabi_idivmod __aeabi_uidivmod \
              __divdi3 __moddi3 __udivdi3 __clzdi2 __clzsi2
FS_FLAGS := $(CD_WARN) -O2 -ffreestanding -fno-builtin -Icore
ARM_CC ?= arm-none-eabi-gcc
ARM_M4F := -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
ARM_M0  := -mcpu=cortex-m0 -mthumb -mfloat-abi=soft
ARM_M3  := -mcpu=cortex-m3 -mthumb -mfloat-abi=soft

freestanding-check: deps-check
	@mkdir -p $(BUILD)/freestanding
	@set -e; check() { \
	  obj=$$1; sfx=$$2; \
	  bad=$$(nm -u "$$obj" | awk '{print $$2}' | grep -vxF -e '' $(foreach s,$(FS_ALLOWED),-e $(s)) || true); \
	  if [ -n "$$bad" ]; then echo "freestanding-check: $$obj needs: $$bad"; exit 1; fi; \
	  exp=$$(printf "%s\n" cd_init_$$sfx cd_outputs_$$sfx cd_qformat_mismatch_$$sfx cd_step_$$sfx cd_step_outputs_$$sfx cd_table_crc_$$sfx | sort | \
	    tr '\n' ' ' | sed 's/ $$//'); \
	  def=$$(nm -g --defined-only "$$obj" | awk '{print $$3}' | sort | tr '\n' ' ' | sed 's/ $$//'); \
	  if [ "$$def" != "$$exp" ]; then echo "freestanding-check: $$obj exports '$$def', not '$$exp'"; exit 1; fi; \
	  echo "freestanding-check: $$obj ok (exports: $$def; undefined: $$(nm -u "$$obj" | awk '{print $$2}' | tr '\n' ' '))"; \
	}; \
	for n in DOUBLE:f64 FLOAT:f32 FIXED:q31; do \
	  $(CC) $(FS_FLAGS) -nostdlib -DCD_NUM=CD_NUM_$${n%%:*} -c core/crankdamp.c -o $(BUILD)/freestanding/host_$${n%%:*}.o; \
	  check $(BUILD)/freestanding/host_$${n%%:*}.o $${n##*:}; \
	done; \
	$(ARM_CC) $(FS_FLAGS) $(ARM_M4F) -DCD_NUM=CD_NUM_FLOAT -c core/crankdamp.c -o $(BUILD)/freestanding/m4f_float.o; \
	check $(BUILD)/freestanding/m4f_float.o f32; \
	for m in M0 M3; do \
	  flags=$$( [ $$m = M0 ] && echo "$(ARM_M0)" || echo "$(ARM_M3)" ); \
	  $(ARM_CC) $(FS_FLAGS) $$flags -DCD_NUM=CD_NUM_FIXED -c core/crankdamp.c -o $(BUILD)/freestanding/$${m}_fixed.o; \
	  check $(BUILD)/freestanding/$${m}_fixed.o q31; \
	done

# An application and a core of different number types must not link: the
# entry points carry the type (crankdamp.h: cd_step_f32, cd_step_q31).
# tests/target/link_app.c is compiled for each CPU of the Cortex-M
# libraries (lib-cortex-m) with -DCD_NUM=CD_NUM_FLOAT and with FIXED and
# linked against each library: only the pairs of one type may link, and
# every other must fail on the undefined entry point of the application's
# type.  Likewise an application with its cd_output sized to the engine
# (-DCD_OUTPUT_MAX_MASS/_SECTION from the generated header) against a core
# of the default size.  Then on the host: a core sized to the reference
# engine runs it, a core one mass smaller refuses its tables in cd_init
# (CD_ERR_DIMENSION).
LC_OUT := $(BUILD)/link-check
LC_FLAGS := $(CD_WARN) -O2 -ffreestanding -Icore -Itables
LC_LIB_TYPE_m4f_float := FLOAT
LC_LIB_TYPE_m3_fixed := FIXED
LC_LIB_TYPE_m0_fixed := FIXED
LC_SFX_FLOAT := f32
LC_SFX_FIXED := q31
LC_N_MASS = $(shell sed -n 's/^\#define CD_RUBY70_N_MASS //p' tables/cd_ruby70.h)
LC_N_SECTION = $(shell sed -n 's/^\#define CD_RUBY70_N_SECTION //p' tables/cd_ruby70.h)
# one link: library, application type, extra flags, name of the case;
# prints the outcome, sets fail=1 when it is not the expected one
define LC_LINK
	o=$(LC_OUT)/$(4); \
	$(ARM_CC) $(LC_FLAGS) $(CM_LIB_$(1)_CPU) -DCD_NUM=CD_NUM_$(2) $(3) -c tests/target/link_app.c -o $$o.app.o && \
	$(ARM_CC) $(LC_FLAGS) $(CM_LIB_$(1)_CPU) -DCD_NUM=CD_NUM_$(2) -c tables/cd_ruby70.c -o $$o.tab.o || exit 1; \
	want=cd_step_$(LC_SFX_$(2))$(if $(3),_m$(LC_N_MASS)_s$(LC_N_SECTION)); \
	if $(ARM_CC) $(CM_LIB_$(1)_CPU) -nostdlib -nostartfiles -Wl,--entry=main $$o.app.o $$o.tab.o \
	     -L$(CM_OUT)/lib -lcrankdamp_$(1) -lgcc -o $$o.elf > $$o.txt 2>&1; then \
	  if [ "$(LC_LIB_TYPE_$(1))" = "$(2)" ] && [ -z "$(3)" ]; then \
	    echo "link-check: $(2) application + libcrankdamp_$(1).a: links ($$want), as it must"; \
	  else echo "link-check: $(2) application $(3) + libcrankdamp_$(1).a: LINKS, it must not"; fail=1; fi; \
	else \
	  if [ "$(LC_LIB_TYPE_$(1))" = "$(2)" ] && [ -z "$(3)" ]; then \
	    cat $$o.txt; echo "link-check: $(2) application + libcrankdamp_$(1).a: does not link"; fail=1; \
	  elif grep -q "undefined reference to .$$want'" $$o.txt; then \
	    echo "link-check: $(2) application$(if $(3), sized to the engine,) + libcrankdamp_$(1).a: refused, undefined $$want"; \
	  else cat $$o.txt; echo "link-check: $(2) application + libcrankdamp_$(1).a: failed, but not on $$want"; fail=1; fi; \
	fi;
endef

link-check: deps-check lib-cortex-m
	@rm -rf $(LC_OUT) && mkdir -p $(LC_OUT)
	@fail=0; \
	$(foreach l,m4f_float m3_fixed m0_fixed,$(foreach a,FLOAT FIXED,$(call LC_LINK,$(l),$(a),,$(l)_$(a)))) \
	$(call LC_LINK,m3_fixed,FIXED,-DCD_OUTPUT_MAX_MASS=$(LC_N_MASS) -DCD_OUTPUT_MAX_SECTION=$(LC_N_SECTION),m3_fixed_sized) \
	for m in $(LC_N_MASS) $$(($(LC_N_MASS) - 1)); do \
	  $(CC) $(CD_WARN) -O2 -Icore -Itables -DCD_NUM=CD_NUM_FIXED -DCD_OUTPUT_MAX_MASS=$$m \
	    -DCD_OUTPUT_MAX_SECTION=$(LC_N_SECTION) tests/target/link_app.c core/crankdamp.c tables/cd_ruby70.c \
	    -o $(LC_OUT)/host_$$m || exit 1; \
	  $(LC_OUT)/host_$$m; rc=$$?; \
	  if [ $$m = $(LC_N_MASS) ] && [ $$rc = 0 ]; then \
	    echo "link-check: host core with cd_output for $$m masses, $(LC_N_SECTION) sections: cd_init accepts the $(LC_N_MASS)-mass tables"; \
	  elif [ $$m != $(LC_N_MASS) ] && [ $$rc = 3 ]; then \
	    echo "link-check: host core with cd_output for $$m masses: cd_init refuses the $(LC_N_MASS)-mass tables (CD_ERR_DIMENSION)"; \
	  else echo "link-check: host core with cd_output for $$m masses: exit status $$rc, not the expected one"; fail=1; fi; \
	done; \
	if [ $$fail = 0 ]; then echo "link-check: ok"; else echo "link-check: FAILED"; fi; exit $$fail

$(OBJ)/bin/bench_core: $(OBJ)/tests/bench/bench_core.o $(LIB_OBJ)
	@mkdir -p $(dir $@)
	@echo "  LD    $(VARIANT) $@"
	$(Q)$(CC) $(CD_LDSAN) $(LDFLAGS) -o $@ $^ $(CD_LDLIBS) $(LDLIBS)

bench: deps-bench all $(OBJ)/bin/bench_core
	@sh tools/scripts/bench.sh $(BUILD)/crankdamp $(OBJ)/bin/bench_core $(REF_INI)

# ---- soak (not in make check) ----------------------------------------------
# The core over SOAK_STEPS steps of a randomised duty in each number type,
# twice: no flag that should not be set, the thermal energy balance, the
# oil temperature against the double build, the same final state
# (tests/soak/soak.c, tests/per_type/soak.c).  Prints its wall time.
SOAK_STEPS ?= 100000000
SOAK_SEED ?= 0x5eed2026
$(OBJ)/bin/soak: $(OBJ)/tests/soak/soak.o $(TTYPE_OBJ) $(LIB_OBJ)
	@mkdir -p $(dir $@)
	@echo "  LD    $(VARIANT) $@"
	$(Q)$(CC) $(CD_LDSAN) $(LDFLAGS) -o $@ $^ $(CD_LDLIBS) $(LDLIBS)

soak: deps-check
	@$(MAKE) --no-print-directory -j$(JOBS) $(OBJ)/bin/soak
	@$(OBJ)/bin/soak $(REF_INI) $(SOAK_STEPS) $(SOAK_SEED)

# ---- install ----------------------------------------------------------------
# make install [PREFIX=/usr/local] [DESTDIR=...]: the CLI, its manual, the
# core's headers, a host static library of the core per number type and a
# pkg-config file for each (crankdamp-f64, crankdamp-f32, crankdamp-q31,
# whose Cflags carry the number type).  make uninstall removes exactly that.
PREFIX     ?= /usr/local
BINDIR     := $(PREFIX)/bin
INCDIR     := $(PREFIX)/include/crankdamp
LIBDIR     := $(PREFIX)/lib
PCDIR      := $(LIBDIR)/pkgconfig
MAN1DIR    := $(PREFIX)/share/man/man1
# the API's headers; the core's internal parts (core/*_impl.h, static
# functions crankdamp.c includes once) are not installed
CORE_HDR   := $(filter-out %_impl.h,$(wildcard core/*.h))
HOST_LIBS  := $(foreach v,$(NUM_TYPES),$(BUILD)/lib/libcrankdamp_$(v).a)
INSTALLED   = $(BINDIR)/crankdamp $(MAN1DIR)/crankdamp.1 \
              $(addprefix $(INCDIR)/,$(notdir $(CORE_HDR))) \
              $(addprefix $(LIBDIR)/,$(notdir $(HOST_LIBS))) \
              $(foreach v,$(NUM_TYPES),$(PCDIR)/crankdamp-$(v).pc)
CD_VERSION_NUMBER = $(shell sed -n 's/^#define CD_VERSION "\(.*\)"/\1/p' tools/cli/version.h)

$(BUILD)/lib/libcrankdamp_%.a: $(OBJ)/core/crankdamp_%.o
	@mkdir -p $(dir $@)
	@echo "  AR    $@"
	$(Q)rm -f $@ && ar rcs $@ $<

$(BUILD)/crankdamp.1: $(CLI) tools/scripts/manpage.sh
	@mkdir -p $(dir $@)
	$(Q)sh tools/scripts/manpage.sh $(CLI) $(CD_VERSION_NUMBER) > $@.tmp && mv $@.tmp $@

$(BUILD)/pc/crankdamp-%.pc: tools/cli/version.h
	@mkdir -p $(dir $@)
	$(Q)printf '%s\n' 'prefix=$(PREFIX)' 'includedir=$${prefix}/include/crankdamp' \
	  'libdir=$${prefix}/lib' '' 'Name: crankdamp-$*' \
	  'Description: crankdamp real-time torsional model of a crankshaft with a viscous damper ($* core)' \
	  'Version: $(CD_VERSION_NUMBER)' \
	  'Cflags: -I$${includedir} -DCD_NUM=$(NUM_$*)' 'Libs: -L$${libdir} -lcrankdamp_$*' > $@

.PHONY: install uninstall install-check
install: all $(HOST_LIBS) $(BUILD)/crankdamp.1 $(foreach v,$(NUM_TYPES),$(BUILD)/pc/crankdamp-$(v).pc)
	install -d $(DESTDIR)$(BINDIR) $(DESTDIR)$(INCDIR) $(DESTDIR)$(LIBDIR) $(DESTDIR)$(PCDIR) \
	  $(DESTDIR)$(MAN1DIR)
	install -m 755 $(BUILD)/crankdamp $(DESTDIR)$(BINDIR)/crankdamp
	install -m 644 $(BUILD)/crankdamp.1 $(DESTDIR)$(MAN1DIR)/crankdamp.1
	install -m 644 $(CORE_HDR) $(DESTDIR)$(INCDIR)/
	install -m 644 $(HOST_LIBS) $(DESTDIR)$(LIBDIR)/
	install -m 644 $(foreach v,$(NUM_TYPES),$(BUILD)/pc/crankdamp-$(v).pc) $(DESTDIR)$(PCDIR)/

uninstall:
	rm -f $(addprefix $(DESTDIR),$(INSTALLED))
	-rmdir $(DESTDIR)$(INCDIR) 2>/dev/null

# Install into a scratch DESTDIR, then build and run a consumer of each
# number type with nothing but the installed CLI (for its tables) and
# `pkg-config --cflags --libs`; run the README's pkg-config and A2L examples
# as written (tests/install/readme_host.sh); then uninstall and check
# nothing is left.
IC := $(BUILD)/install-check
install-check: deps-check
	@rm -rf $(IC) && mkdir -p $(IC)
	@$(MAKE) --no-print-directory install DESTDIR=$(abspath $(IC))/root PREFIX=/usr/local > $(IC)/install.txt 2>&1 || \
	  { cat $(IC)/install.txt; exit 1; }
	@set -e; root=$(abspath $(IC))/root; \
	  export PKG_CONFIG_PATH=$$root/usr/local/lib/pkgconfig PKG_CONFIG_SYSROOT_DIR=$$root; \
	  $$root/usr/local/bin/crankdamp tables $(REF_INI) -o $(IC) --quiet; \
	  for v in $(NUM_TYPES); do \
	    $(CC) $(CD_WARN) -O2 -I$(IC) tests/install/consumer.c $(IC)/cd_ruby70.c \
	      $$(pkg-config --cflags --libs crankdamp-$$v) -lm -o $(IC)/consumer_$$v; \
	    echo "install-check: $$v: $$($(IC)/consumer_$$v)"; \
	  done; \
	  man1=$$root/usr/local/share/man/man1/crankdamp.1; \
	  ncmd=$$($$root/usr/local/bin/crankdamp --help | grep -c '^  [a-z][a-z]*  '); \
	  nsec=$$(grep -c '^\.SH COMMAND ' $$man1); \
	  if [ "$$ncmd" != "$$nsec" ]; then echo "install-check: the manual has $$nsec command sections for $$ncmd commands"; exit 1; fi; \
	  echo "install-check: crankdamp.1 has a section for each of the $$ncmd commands"; \
	  impl=$$(cd $$root/usr/local/include/crankdamp && ls *_impl.h 2>/dev/null || true); \
	  if [ -n "$$impl" ]; then echo "install-check: internal parts of the core installed: $$impl"; exit 1; fi; \
	  echo "install-check: $$(ls $$root/usr/local/include/crankdamp | wc -l) headers of the API installed, no internal part (core/*_impl.h)"; \
	  tests/install/readme_host.sh $$root $(IC)/readme; \
	  $(MAKE) --no-print-directory uninstall DESTDIR=$$root PREFIX=/usr/local > /dev/null; \
	  left=$$(find $$root -type f); \
	  if [ -n "$$left" ]; then echo "install-check: uninstall left $$left"; exit 1; fi; \
	  echo "install-check: installed, consumed through pkg-config in 3 number types, uninstalled clean"

# ---- cmake-check -------------------------------------------------------------
# The CMake build (CMakeLists.txt, cmake/) the three ways a project takes it:
#   firmware   tests/cmake/firmware with cmake/arm-none-eabi.cmake: the
#              an386_float scenario image, the core by add_subdirectory with
#              the M4F kernels, its tables generated at build time by the CLI
#              the Makefile builds for it; run under QEMU with the command line
#              of qemu-check (tests/target/target.mk), every record
#              bit-compared with the host twin
#   host       tests/cmake/host: FetchContent from this tree, consumer.c on
#              crankdamp::core_f64 and tables from CRANKDAMP_CLI
#   installed  `cmake --install` into a scratch prefix, tests/cmake/installed
#              by find_package(crankdamp), consumer.c on crankdamp::core_f32
# Logs in $(BUILD)/cmake-check/*.txt.  The calling make's MAKEFLAGS are not
# handed to CMake's builds.
CMK := $(BUILD)/cmake-check
.PHONY: cmake-check
# (prerequisites are read before cortex-m.mk defines CM_OUT: $(BUILD)/cortex-m)
cmake-check: deps-check deps-target all $(BUILD)/cortex-m/compare $(BUILD)/cortex-m/host_float.rec
	@rm -rf $(CMK) && mkdir -p $(CMK)
	@set -e; unset MAKEFLAGS MFLAGS MAKELEVEL; cmk=$(abspath $(CMK)); cli=$(abspath $(BUILD)/crankdamp); \
	run() { log=$$1; shift; "$$@" >> $$cmk/$$log.txt 2>&1 || \
	  { cat $$cmk/$$log.txt; echo "cmake-check: $$log: '$$*' failed"; exit 1; }; }; \
	run firmware cmake -S tests/cmake/firmware -B $$cmk/firmware \
	  -DCMAKE_TOOLCHAIN_FILE=$(abspath cmake/arm-none-eabi.cmake); \
	run firmware cmake --build $$cmk/firmware -j $(JOBS); \
	elf=$$cmk/firmware/an386_float.elf; \
	timeout $(CM_TIMEOUT) $(CM_QEMU) -M $(CM_an386_float_MACHINE) \
	  -nographic -monitor none -serial none -icount shift=0,sleep=off \
	  -semihosting-config enable=on,target=native,arg=$$elf,arg=$$cmk/an386_float.rec \
	  -kernel $$elf > $$cmk/an386_float.log 2>&1 || { cat $$cmk/an386_float.log; echo "cmake-check: firmware: QEMU failed"; exit 1; }; \
	r=$$(sed -n 's/^cm-result //p' $$cmk/an386_float.log); \
	[ -n "$$r" ] || { cat $$cmk/an386_float.log; echo "cmake-check: firmware: no result"; exit 1; }; \
	echo "cmake-check: firmware (arm-none-eabi.cmake, add_subdirectory, m4f) on $(CM_an386_float_MACHINE): $$r"; \
	c=$$($(CM_OUT)/compare $$cmk/an386_float.rec $(CM_OUT)/host_float.rec float 2>&1) || \
	  { echo "$$c"; echo "cmake-check: firmware: records differ from the host twin"; exit 1; }; \
	echo "cmake-check: firmware: $$c"; \
	run host cmake -S tests/cmake/host -B $$cmk/host -DCRANKDAMP_SOURCE_DIR=$(CURDIR) -DCRANKDAMP_CLI=$$cli; \
	run host cmake --build $$cmk/host -j $(JOBS); \
	echo "cmake-check: host (FetchContent, core_f64): $$($$cmk/host/consumer)"; \
	run installed cmake -S . -B $$cmk/top; \
	run installed cmake --build $$cmk/top -j $(JOBS); \
	run installed cmake --install $$cmk/top --prefix $$cmk/prefix; \
	impl=$$(cd $$cmk/prefix/include/crankdamp && ls *_impl.h 2>/dev/null || true); \
	if [ -n "$$impl" ]; then echo "cmake-check: internal parts of the core installed: $$impl"; exit 1; fi; \
	run installed cmake -S tests/cmake/installed -B $$cmk/installed -DCMAKE_PREFIX_PATH=$$cmk/prefix \
	  -DCRANKDAMP_CLI=$$cli; \
	run installed cmake --build $$cmk/installed; \
	echo "cmake-check: installed (find_package, core_f32): $$($$cmk/installed/consumer)"; \
	echo "cmake-check: ok"

# Debian packages per use (tools/scripts/deps.sh): installed when run as
# root, otherwise the exact apt-get command is printed
.PHONY: deps-check deps-demo deps-bench deps-target deps-fuzz deps-coverage fuzz fuzz-replay coverage
deps:
	@sh tools/scripts/deps.sh build check demo bench target fuzz coverage
deps-check:
	@sh tools/scripts/deps.sh build check
deps-demo:
	@sh tools/scripts/deps.sh build demo
deps-fuzz:
	@sh tools/scripts/deps.sh build check fuzz
deps-coverage:
	@sh tools/scripts/deps.sh build check coverage
deps-bench:
	@sh tools/scripts/deps.sh build bench
deps-target:
	@sh tools/scripts/deps.sh target

clean:
	rm -rf $(BUILD)

# The core for Cortex-M (flags, CPUs, static libraries), then the images
# that verify it under QEMU: target, qemu-check, target-report, target-profile
include port/cortex-m/cortex-m.mk
include tests/target/target.mk

%.d: ;
-include $(shell find $(BUILD)/obj -name '*.d' 2>/dev/null)
