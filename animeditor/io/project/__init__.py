"""Project files (``.animproj``): load, save, schema validation, migrations, errors.

``load`` (parse, migrate, validate, build: all or nothing), ``save`` (deterministic JSON, written
atomically), ``json_schema`` (the small validator of ``resources/schema/project.schema.json``),
``migrations`` (older format versions to the current one), ``errors`` (:class:`ProjectError`, every
problem naming its JSON path).

May import: ``core`` and ``io``'s top-level modules (``atomic_write``). Imported by: ``io.gltf``
(import writes a project), the gui and the cli.
"""
