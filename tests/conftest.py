import pytest
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.systems.framework import DiagramBuilder

from biped_drake import model
from biped_drake.config import load_scenario


@pytest.fixture(scope="session")
def scenario():
    return load_scenario()


@pytest.fixture(scope="session")
def walker(scenario):
    from biped_drake.walker import Walker

    return Walker.from_scenario(scenario)


@pytest.fixture(scope="session")
def plant():
    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlantSceneGraph(builder, 0.001)
    model.add_biped(plant)
    plant.Finalize()
    return plant
