# The two commands of the README's quick start. Everything else is plain CMake.
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
CTEST_ARGS ?=

.PHONY: deps configure build test demo clean

deps:
	bash tools/install_deps.sh

configure: deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

# Tests that SIGKILL Fast DDS processes leave their shared-memory segments in /dev/shm;
# `fastdds shm clean` removes those no live process holds (pass or fail, ctest's status is kept).
test: build
	cd $(BUILD_DIR) && { ctest --output-on-failure -j $(JOBS) $(CTEST_ARGS); rc=$$?; \
	  fastdds shm clean > /dev/null 2>&1 || true; exit $$rc; }

demo: build
	bash tools/demo.sh $(BUILD_DIR)

clean:
	rm -rf $(BUILD_DIR)
