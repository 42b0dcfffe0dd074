"""
Design sweeps: many analyses of one robot's variants, run as tasks on Dask.

A sweep file lists what varies (orientations, orientation sets, design changes) and what each
case computes (``spec``); a worker runs one case (``cases``); ``engine`` runs them on a local
or a given Dask cluster and journals each record as it arrives (``table``).
"""
