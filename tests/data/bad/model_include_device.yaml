include: /dev/zero
