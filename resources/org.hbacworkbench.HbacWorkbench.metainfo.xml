<?xml version="1.0" encoding="UTF-8"?>
<component type="desktop-application">
  <id>org.hbacworkbench.HbacWorkbench</id>
  <metadata_license>CC0-1.0</metadata_license>
  <project_license>MIT</project_license>
  <name>HBAC Workbench</name>
  <summary>Train hierarchical adaptive critics to balance a pole on a cart</summary>
  <developer_name>HBAC Workbench developers</developer_name>
  <description>
    <p>
      HBAC Workbench implements J. W. Jameson's "Reinforcement Control with Hierarchical
      Backpropagated Adaptive Critics" (1990): the cart-pole plant of the paper, the Indirect and
      Direct Backpropagated Adaptive Critics that learn to balance the pole and keep the cart
      centred, the two-level critic with its phases I to IV, and Response Induction learning.
    </p>
    <p>Features:</p>
    <ul>
      <li>Training in the background while the window animates the cart-pole and plots the learning curves</li>
      <li>Every learning rate, gain and exploration parameter editable while training runs</li>
      <li>Presets for every experiment of the paper, and a one-click reproduction of its tables</li>
      <li>Sweeps over seeds and parameter grids on all cores</li>
      <li>Agents saved and resumed exactly; plots exported as PNG, PDF, SVG or CSV</li>
      <li>A command line, hbac-cli, for headless experiments and scripted figures</li>
    </ul>
  </description>
  <launchable type="desktop-id">org.hbacworkbench.HbacWorkbench.desktop</launchable>
  <provides>
    <binary>hbac</binary>
    <binary>hbac-cli</binary>
  </provides>
  <categories>
    <category>Science</category>
    <category>ArtificialIntelligence</category>
  </categories>
  <keywords>
    <keyword>cart-pole</keyword>
    <keyword>reinforcement learning</keyword>
    <keyword>adaptive critic</keyword>
    <keyword>neural network</keyword>
  </keywords>
  <content_rating type="oars-1.1"/>
  <releases>
    <release version="0.1.0" date="2026-12-13"/>
  </releases>
</component>
