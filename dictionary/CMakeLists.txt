# mien_dictionary: the nonverbal dictionary (see dictionary.h).
