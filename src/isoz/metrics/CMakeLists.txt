# isoz_metrics: Metro-style symmetric surface distance.
# (Defines target isoz_metrics, linking isoz_dc and the spatial index library.)
