// Bundle entry for the report's 3D view: exposes the three.js pieces, the URDF
// loader and orbit controls as window.BodytwinThree (viewer.js uses them).
import { Scene, PerspectiveCamera, WebGLRenderer, Color, AmbientLight, DirectionalLight, Mesh, MeshStandardMaterial,
  MeshBasicMaterial, SphereGeometry, CylinderGeometry, BoxGeometry, Vector3, Quaternion, Group, GridHelper, AxesHelper,
  Box3 } from 'three';
import URDFLoader from 'urdf-loader';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
window.BodytwinThree = { Scene, PerspectiveCamera, WebGLRenderer, Color, AmbientLight, DirectionalLight, Mesh,
  MeshStandardMaterial, MeshBasicMaterial, SphereGeometry, CylinderGeometry, BoxGeometry, Vector3, Quaternion, Group,
  GridHelper, AxesHelper, Box3, URDFLoader, OrbitControls };
