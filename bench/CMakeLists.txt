include(NaokitSubdirs)
naokit_add_subdirs()
