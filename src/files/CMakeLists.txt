# The lowest layer that writes files: the one atomic writer every file the project writes goes through, and
# the output folder a command makes. The standard library and POSIX only.
semiactive_add_component(files)
