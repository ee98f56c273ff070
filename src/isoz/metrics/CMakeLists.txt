# Sources of src/isoz/metrics (target isoz).
