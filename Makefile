# naokit: the two commands of the README, and the steps they are made of.
#   make demo   set-up, native build, the main job on the project's own generated input
#   make test   set-up and every test: native -Werror, ASan+UBSan, Geode cross build under qemu, format
JOBS ?= $(shell nproc)
GEN  := -G Ninja
# Line tables only (what sanitizer reports and profiles need) and the tests in unity batches: both cut
# the compile time, which is most of `make test` (docs/building.md, "CMake options").
DEBUG_INFO ?= lines
UNITY_TESTS ?= ON
GEN  += -DNAOKIT_DEBUG_INFO=$(DEBUG_INFO) -DNAOKIT_UNITY_TESTS=$(UNITY_TESTS)
NATIVE := build/native
ASAN   := build/asan
GEODE  := build/geode
CTEST_FLAGS := --output-on-failure --timeout 600 -j $(JOBS)

.PHONY: setup demo test native asan geode format format-fix test-native test-asan test-geode clean

setup:
	@bash scripts/setup.sh

native: setup
	cmake -S . -B $(NATIVE) $(GEN) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DNAOKIT_WERROR=ON
	cmake --build $(NATIVE) -j $(JOBS)

asan: setup
	cmake -S . -B $(ASAN) $(GEN) -DCMAKE_BUILD_TYPE=Debug -DNAOKIT_WERROR=ON -DNAOKIT_SANITIZE=ON -DNAOKIT_BUILD_BENCH=OFF
	cmake --build $(ASAN) -j $(JOBS)

geode: setup
	cmake -S . -B $(GEODE) $(GEN) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DNAOKIT_WERROR=ON \
	  -DCMAKE_TOOLCHAIN_FILE=$(CURDIR)/toolchain/geode-i586.cmake
	cmake --build $(GEODE) -j $(JOBS)

test-native: native
	cd $(NATIVE) && ctest $(CTEST_FLAGS)

test-asan: asan
	cd $(ASAN) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1 ctest $(CTEST_FLAGS)

test-geode: geode
	cd $(GEODE) && ctest $(CTEST_FLAGS)

format:
	@bash scripts/check-format.sh

format-fix:
	@bash scripts/check-format.sh --fix

demo: native
	@bash scripts/demo.sh $(NATIVE)

test: setup
	@bash scripts/test-all.sh

clean:
	rm -rf build
