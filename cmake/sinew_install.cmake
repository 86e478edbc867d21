# Installation and the relocatable package config (find_package(sinew ... COMPONENTS ...)).
