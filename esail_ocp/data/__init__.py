"""The shipped NEA catalogues (see ``README.md`` here for their provenance and credits) and their reader,
:mod:`esail_ocp.data.catalogues`."""
