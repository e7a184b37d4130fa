"""The presentation layer: what a reader sees.

* :mod:`.style` -- one figure style and one colour per method, for 2D figures and 3D scenes;
* :mod:`.model_figures`, :mod:`.learning_figures`, :mod:`.experiment_figures` -- figures;
* :mod:`.tables` -- result tables; :mod:`.display` -- figures as notebook images;
* :mod:`.widgets` -- the ipywidgets explorer (needs the ``course`` extra);
* :mod:`.delta` -- the meshcat delta robot carrying the load (needs the ``course`` extra).

Nothing is imported here, so that the optional extras load only where used.
"""
