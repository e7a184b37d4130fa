# Table of contents (Jupyter Book 1). The strict build fails on a listed file that does not
# exist: add a chapter under "Chapters" when its notebook is committed, in chapter order
# (01_base_excited_mass, 02_differential_flatness, 03_double_dqn, 04_experimental_comparison, 05_classical_toolbox, 06_what_comes_after).
# The chapters are numbered 1., 2., ... in toc order, which also numbers their exercises
# (Exercise 2.1 is elastolab.exercises.check("2.1", ...)).
format: jb-book
root: book/intro
parts:
  - caption: Before you start
    chapters:
      - file: book/notation
  - caption: Chapters
    numbered: true
    chapters:
      - file: chapters/01_base_excited_mass
      - file: chapters/02_differential_flatness
      - file: chapters/03_double_dqn
      - file: chapters/04_experimental_comparison
      - file: chapters/05_classical_toolbox
      - file: chapters/06_what_comes_after
  - caption: Back matter
    chapters:
      - file: book/references
