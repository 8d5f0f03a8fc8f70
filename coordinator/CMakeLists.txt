# DDS types (being written).
