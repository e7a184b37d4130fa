"""The evaluation layer: how good a design is.

* :mod:`.metrics` -- the paper's figure of merit, the residual acceleration after arrival;
* :mod:`.testbed` -- a virtual robot testbed (servo lag, sensors, scatter);
* :mod:`.experiments` -- the paper's experiments (Figs. 3-5) as seeded runs;
* :mod:`.comparison` -- the paper's claims and the numbers that test them;
* :mod:`.analysis` -- sweeps, closed forms and crossings on the exact model;
* :mod:`.effort` -- implementation effort per method, measured on this package.
"""
