# The two commands a newcomer types:  `make book`  and  `make test`.
# Each sets everything up from a fresh clone: the virtual environment .venv from
# requirements.txt, the pinned npm packages (npm ci), and the book's offline assets.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
COURSE_STAMP := $(VENV)/.course-installed
STAMP  := $(VENV)/.installed
NPM_STAMP := node_modules/.installed

.PHONY: book test unit browser assets course-check clean

# The student's install (README): the package with its `course` extra, pinned by requirements.txt.
# The venv is made without pip and pip is put in by the system's pip (3 s; `venv`'s own ensurepip
# compiles every file of pip and takes 9-11 s); ensurepip stays the fallback.
# pip does not compile what it installs (--no-compile): it would compile every file, one after
# another (76 s of the 124 s the student's install took), and `compileall` of the whole venv still
# took 57 s + 19 s on both cores. Python compiles a module when it is first imported and caches the
# bytecode, so only what is used is compiled, once. Some machines set PYTHONDONTWRITEBYTECODE=1
# (this one does): then nothing would be cached and every process would compile again, so the
# recipes here run without it: bytecode then lands in the __pycache__ folders next to the code
# that is imported (in .venv and this clone; also the system pip's, where that folder is writable).
unexport PYTHONDONTWRITEBYTECODE
PIP := $(BIN)/pip install --quiet --no-compile
# Two processes side by side on two cores: one numpy/torch thread each (set for the unit tests'
# two workers; book/execute.py sets its kernels' share itself).
ONE_THREAD := OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1
$(COURSE_STAMP): requirements.txt pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv --without-pip $(VENV)
	test -x $(BIN)/pip || $(PYTHON) -m pip --python $(BIN)/python install --quiet --no-compile \
	    --upgrade pip || { $(BIN)/python -m ensurepip && $(PIP) --upgrade pip; }
	$(PIP) -c requirements.txt -e ".[course]"
	touch $@

# The developer tools on top: book build, tests, browser driver (exact pins in requirements.txt).
$(STAMP): $(COURSE_STAMP)
	$(PIP) -r requirements.txt
	touch $@

# JavaScript the offline book serves (require.js, the ipywidgets manager, MathJax), exactly as
# pinned in package-lock.json. Never committed: node_modules/ and book/_extra/ are gitignored.
$(NPM_STAMP): package.json package-lock.json
	npm ci --no-audit --no-fund --loglevel=error
	touch $@

## assets: copy the scripts and the meshcat viewer into book/_extra/ (served from the site root)
assets: $(STAMP) $(NPM_STAMP)
	$(BIN)/python book/assets.py

# The notebook cache (_build/.jupyter_cache) keys on a notebook's code only: when the package
# changes, the cached outputs may be stale: the cache and the parsed pages (.doctrees, or Sphinx
# would not even re-read an unchanged notebook) are dropped, and every notebook re-runs.
PACKAGE_FILES := $(shell find elastolab -type f \( -name '*.py' -o -path 'elastolab/data/*' \) 2>/dev/null)
PACKAGE_STAMP := _build/.package-stamp
$(PACKAGE_STAMP): $(PACKAGE_FILES)
	rm -rf _build/.jupyter_cache _build/.doctrees
	mkdir -p _build
	touch $@

## course-check: every chapter executes in the student's environment (CI runs it before the tools)
# As the book runs them (book/execute.py: static explorers, one chapter per core) and into the
# build's notebook cache, which `make book` then finds filled: each chapter runs once for both.
# --strict runs every chapter even if cached. Then the live explorer panels that Jupyter shows
# (ipywidgets, a Plotly FigureWidget) are built: every method with the design mass, and
# chapter 1's stiffness and damping sliders.
course-check: $(COURSE_STAMP) $(PACKAGE_STAMP)
	ELASTOLAB_STATIC_BOOK=1 $(BIN)/python book/execute.py --strict _build
	$(ONE_THREAD) $(BIN)/python -c "from elastolab.presentation.widgets import explorer; \
	    explorer(design_mismatch=True).widget; explorer(methods=('solid',), stiffness_damping=True).widget; \
	    print('course-check: the live explorer panels build')"

## book: build the course book strictly into _build/html (notebooks executed, cached)
# ELASTOLAB_STATIC_BOOK=1: the explorers show only their static version (no live widget state).
# book/execute.py first runs the chapters the cache lacks, one per core, into the build's cache.
book: assets $(PACKAGE_STAMP)
	ELASTOLAB_STATIC_BOOK=1 $(BIN)/python book/execute.py _build
	ELASTOLAB_STATIC_BOOK=1 $(BIN)/jupyter-book build -W -n --keep-going .

## unit: unit tests, doctests and every notebook under nbval
unit: $(STAMP)
	$(ONE_THREAD) $(BIN)/python -m pytest -n 2 --dist loadfile

## browser: every page of the built book in headless Chromium, offline (needs /usr/bin/chromium)
browser: $(STAMP)
	$(BIN)/python -m pytest -n 2 --dist worksteal tests_browser

## test: unit tests -> strict book build -> browser suite
test: unit book browser

clean:
	rm -rf _build book/_extra
