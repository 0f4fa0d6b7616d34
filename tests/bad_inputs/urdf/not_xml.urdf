Bad input: this file is not XML at all. <robot name="x"
