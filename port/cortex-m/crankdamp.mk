# crankdamp.mk - the crankdamp core for a firmware project's own make.
#
#   CRANKDAMP_ROOT   := path/to/crankdamp      (required)
#   CRANKDAMP_NUM    := FLOAT | FIXED | DOUBLE (default FIXED)
#   the engine's generated tables, cd_NAME.c and cd_NAME.h, either
#   CRANKDAMP_INI    := path/to/engine.ini     generated from this description
#                       (the host CLI, built in CRANKDAMP_ROOT with the host
#                       gcc) into CRANKDAMP_TABLES, default crankdamp-tables
#                       beside the makefile; NAME from the file's name
#   or
#   CRANKDAMP_ENGINE := NAME                   tables generated already
#   CRANKDAMP_TABLES := DIR                    (`crankdamp tables FILE -o DIR`,
#                       or `make target ENGINE=FILE` in CRANKDAMP_ROOT);
#                       default: the reference, ruby70 in CRANKDAMP_ROOT/tables
#   include $(CRANKDAMP_ROOT)/port/cortex-m/crankdamp.mk
#
# then add $(CRANKDAMP_SRC) to the sources (the core and the engine's
# tables) and $(CRANKDAMP_CPPFLAGS) to the preprocessor flags of every file
# that includes crankdamp.h or the tables' header $(CRANKDAMP_TABLES_H) (the
# define selects the number type: core, tables and callers must agree); a
# file that includes the tables' header should depend on $(CRANKDAMP_TABLES_H)
# so that the tables are generated first.  The fragment defines no default
# goal.  The core needs no libc and no libm; with FIXED on a CPU without a
# 64-bit multiply or divide instruction it calls libgcc (__aeabi_lmul,
# __aeabi_ldivmod, ...), which every arm-none-eabi link has.
#
#   CRANKDAMP_KERNEL := m4f   (FLOAT on a Cortex-M4F: fused multiply-adds
#                              and the assembly inner kernels; bit-identical
#                              to the host build with -DCD_FMA)
#   CRANKDAMP_KERNEL := m3    (FIXED on a Cortex-M3/M4: the SMLAL inner
#                              kernels; bit-identical to the C loops)
#   CRANKDAMP_CONST_Q := yes  (FIXED: the engine's Q formats as compile-time
#                              constants, from its generated header; the core
#                              then accepts only tables with those formats:
#                              cd_init returns CD_ERR_QFORMAT otherwise)
CRANKDAMP_INI ?=
ifneq ($(CRANKDAMP_INI),)
  CRANKDAMP_ENGINE ?= $(basename $(notdir $(CRANKDAMP_INI)))
  CRANKDAMP_TABLES ?= crankdamp-tables
endif
CRANKDAMP_ENGINE ?= ruby70
CRANKDAMP_TABLES ?= $(CRANKDAMP_ROOT)/tables
CRANKDAMP_NUM ?= FIXED
CRANKDAMP_KERNEL ?=
CRANKDAMP_TABLES_H := $(CRANKDAMP_TABLES)/cd_$(CRANKDAMP_ENGINE).h
CRANKDAMP_SRC := $(CRANKDAMP_ROOT)/core/crankdamp.c $(CRANKDAMP_TABLES)/cd_$(CRANKDAMP_ENGINE).c
CRANKDAMP_INC := $(CRANKDAMP_ROOT)/core $(CRANKDAMP_TABLES)
CRANKDAMP_DEFS := -DCD_NUM=CD_NUM_$(CRANKDAMP_NUM)
ifeq ($(CRANKDAMP_KERNEL),m4f)
  CRANKDAMP_SRC += $(CRANKDAMP_ROOT)/port/cortex-m/cd_matvec4_m4f.S
  CRANKDAMP_DEFS += -DCD_FMA -DCD_MATVEC4_GROUPS=cd_matvec4_groups_f32 -DCD_BLOCKS2=cd_blocks2_f32 \
                    -DCD_MATVEC_ROW=cd_matvec_row_f32
endif
ifeq ($(CRANKDAMP_CONST_Q),yes)
  CRANKDAMP_DEFS += -DCD_CONST_Q=CD_$(shell echo $(CRANKDAMP_ENGINE) | tr a-z A-Z)_ \
                    -DCD_CONST_Q_HEADER='"cd_$(CRANKDAMP_ENGINE).h"'
endif
ifeq ($(CRANKDAMP_KERNEL),m3)
  CRANKDAMP_SRC += $(CRANKDAMP_ROOT)/port/cortex-m/cd_matvec4_m3.S
  CRANKDAMP_DEFS += -DCD_MATVEC4_GROUPS=cd_matvec4_groups_q31 -DCD_BLOCKS2=cd_blocks2_q31
endif
CRANKDAMP_CPPFLAGS := $(addprefix -I,$(CRANKDAMP_INC)) $(CRANKDAMP_DEFS)

# the tables from CRANKDAMP_INI (the rules keep the includer's default goal)
ifneq ($(CRANKDAMP_INI),)
CRANKDAMP_GOAL_ := $(.DEFAULT_GOAL)
$(CRANKDAMP_TABLES_H): $(CRANKDAMP_INI)
	@mkdir -p $(CRANKDAMP_TABLES)
	@env -u MAKEFLAGS -u MAKELEVEL $(MAKE) --no-print-directory -C $(CRANKDAMP_ROOT) all > /dev/null
	$(CRANKDAMP_ROOT)/build/crankdamp tables $(CRANKDAMP_INI) -o $(CRANKDAMP_TABLES) --quiet
$(CRANKDAMP_TABLES)/cd_$(CRANKDAMP_ENGINE).c: $(CRANKDAMP_TABLES_H)
.DEFAULT_GOAL := $(CRANKDAMP_GOAL_)
endif
