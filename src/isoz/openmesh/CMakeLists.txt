# Sources of src/isoz/openmesh (target isoz).
