// placeholder until the bad-input harness lands (helper-2 replaces this file)
