"""The revision manifest (placeholder: engineer H1 adds the manifest; this file only lets the import contracts name the package)."""
