"""The shipped NEA catalogues (see ``README.md`` here for their provenance and credits) and their
readers (:mod:`esail_ocp.data.catalogues`), which check each record (:mod:`~esail_ocp.data.validation`)
into one table (:mod:`~esail_ocp.data.table`) whose bodies are found by designation
(:mod:`~esail_ocp.data.designations`)."""
