# The documentation site (issue 23): `make docs` on a fresh clone, the browser tests of the
# built site, then publishing docs/_build/html to GitHub Pages from the main branch.
name: docs

on:
  push:
    branches: [main]
  pull_request:
  workflow_dispatch:

permissions:
  contents: read

concurrency:
  group: docs-${{ github.ref }}
  cancel-in-progress: true

jobs:
  build:
    runs-on: ubuntu-24.04
    timeout-minutes: 30
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      - uses: actions/setup-node@v4      # npm pack fetches the pages' JavaScript (site-js.lock.json)
        with:
          node-version: "22"
      - name: Build the site (warnings are errors)
        run: make docs
      - name: Test the built site in Chromium (file:// and http)
        env:
          CI: "true"
          MVT_DOCS_SITE: docs/_build/html
          MVT_CHROMIUM: /usr/bin/google-chrome   # preinstalled on GitHub's Ubuntu images
        run: .venv/bin/python -m pytest tests/test_docs.py -q
      - uses: actions/upload-pages-artifact@v3
        with:
          path: docs/_build/html

  deploy:
    if: github.event_name == 'push' && github.ref == 'refs/heads/main'
    needs: build
    runs-on: ubuntu-24.04
    permissions:
      pages: write
      id-token: write
    environment:
      name: github-pages
      url: ${{ steps.deployment.outputs.page_url }}
    steps:
      - id: deployment
        uses: actions/deploy-pages@v4
