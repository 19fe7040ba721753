# Builds the compiled deSolve model with R's own toolchain (R CMD SHLIB), out of the source tree.
# make -C bench/peers            -> build/peers/ex3_2_model.so
ROOT := $(abspath $(dir $(lastword $(MAKEFILE_LIST)))/../..)
OUT := $(ROOT)/build/peers
SO := $(OUT)/ex3_2_model.so

all: $(SO)

$(SO): ex3_2_model.c
	mkdir -p $(OUT)
	cp ex3_2_model.c $(OUT)/ex3_2_model.c
	cd $(OUT) && R CMD SHLIB -o ex3_2_model.so ex3_2_model.c

clean:
	rm -f $(OUT)/ex3_2_model.so $(OUT)/ex3_2_model.o $(OUT)/ex3_2_model.c

.PHONY: all clean
